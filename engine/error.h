// The one base of the project's exceptions: a message and a kind that says what went wrong in
// terms a caller can act on (the command line turns the kind into its exit code).
//
// Each module keeps its own error classes (TextFileError, FileError, RigError, ...) for what
// they carry and for precise catches; deriving them from Error lets a top level handle all of
// them in one place.
#pragma once

#include <stdexcept>
#include <string>

namespace a3d {

enum class ErrorKind {
  kBadInput,     // an input (file, mesh, clip, library) cannot be read or used
  kCannotWrite,  // an output cannot be written
  kCancelled,    // the user asked the work to stop
  kUsage,        // the request itself is malformed (a command line, an option's value)
  kInternal,     // a bug: something the code should never let happen
};

// "bad input", "cannot write", "cancelled", "usage", "internal".
constexpr const char* error_kind_name(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kBadInput:
      return "bad input";
    case ErrorKind::kCannotWrite:
      return "cannot write";
    case ErrorKind::kCancelled:
      return "cancelled";
    case ErrorKind::kUsage:
      return "usage";
    case ErrorKind::kInternal:
      return "internal";
  }
  return "internal";
}

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

}  // namespace a3d
