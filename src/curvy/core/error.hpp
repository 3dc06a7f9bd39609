#pragma once
// Errors for expected failures (bad file, bad mesh, bad setting). Library code
// throws these; only the application layer turns them into exit codes.
#include <stdexcept>
#include <string>

namespace curvy {

/// What kind of failure, so the CLI can pick an exit code and the GUI a message.
enum class ErrorKind {
  BadInput,     ///< a file that cannot be read or parsed, or a mesh that cannot be printed
  BadSettings,  ///< an unknown key or an out-of-range value
  Io,           ///< the file system refused (missing file, no permission, disk full)
  Cancelled,    ///< the user cancelled a long operation
  Internal      ///< a bug: an invariant did not hold
};

/// An error whose message says what went wrong, where, and what to do.
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

/// Thrown by long operations when their cancel token is set.
class Cancelled : public Error {
 public:
  Cancelled() : Error(ErrorKind::Cancelled, "cancelled") {}
};

}  // namespace curvy
