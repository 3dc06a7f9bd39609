#pragma once
// Invariants inside algorithms: CURVY_ASSERT(condition, "what should hold"). A failed
// invariant is a bug, not bad input: it throws Error(ErrorKind::Internal) naming the
// file, line and condition, so the CLI exits with its internal-error code and the Studio
// keeps the user's work and shows the message instead of dying. Checked in every build;
// keep the conditions cheap (no loops over the data).
#include <string>

#include "curvy/core/error.hpp"

namespace curvy::detail {
[[noreturn]] inline void assertion_failed(const char* condition, const char* what, const char* file, int line) {
  throw Error(ErrorKind::Internal, std::string("internal error (a bug, please report it): ") + what + " [" +
                                       condition + " at " + file + ":" + std::to_string(line) + "]");
}
}  // namespace curvy::detail

#define CURVY_ASSERT(condition, what) \
  ((condition) ? static_cast<void>(0) : ::curvy::detail::assertion_failed(#condition, what, __FILE__, __LINE__))
