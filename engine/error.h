// The one base of the project's exceptions: a message and a kind that says what went wrong in
// terms a caller can act on (the command line turns the kind into its exit code).
//
// Each module keeps its own error classes (TextFileError, FileError, RigError, ...) for what
// they carry and for precise catches; deriving them from Error lets a top level handle all of
// them in one place. Nothing in app/, engine/, skeleton/ or animation/ throws anything else (a
// test searches the sources for a throw of a standard exception), so a failure never reaches
// the user as the wrong exit code.
//
// Which kind: what the caller can do about it. Data that came from a file, a library or a
// job's inputs and cannot be used is kBadInput (a job's Run refusing what Validate refuses
// included: its inputs came from somewhere). A choice the user named that does not exist (a
// part, a preset, a file extension) is kUsage. A broken promise between our own functions
// (arrays that should agree in size, a parameter every caller validates first) is kInternal.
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
