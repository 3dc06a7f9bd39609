#pragma once
// Shared by the libFuzzer targets: the readers take paths, so each input is
// written to one scratch file per process; a curvy::Error is the contract for
// bad input (anything else, a crash or a sanitizer report, is a finding).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "curvy/core/error.hpp"

namespace curvy::fuzz {

/// Writes the input to /tmp/curvy-fuzz-PID.EXT and returns the path.
inline std::filesystem::path scratch_file(const uint8_t* data, size_t size, const char* ext) {
  static const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("curvy-fuzz-" + std::to_string(::getpid()) + ext);
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                             static_cast<std::streamsize>(size));
  return p;
}

}  // namespace curvy::fuzz
