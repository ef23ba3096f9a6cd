// Heavy libraries that only some commands need (FFmpeg, assimp, libcrypto, ...) are opened
// with dlopen on first use, so that `animate3d --version`, `info` and `rig` map none of them
// and start as fast as a small program. Each library is asked for by its versioned soname
// (libavcodec.so.59, not libavcodec.so): the headers it was compiled against describe that
// ABI, and the unversioned link exists only with the -dev package.
#pragma once

#include "engine/error.h"

#include <string>

namespace a3d {

// A library that is missing, or that lacks a function, on this machine.
class SharedLibraryError : public Error {
 public:
  SharedLibraryError(ErrorKind kind, const std::string& what) : Error(kind, what) {}
};

// An opened library; it stays loaded for the rest of the process (nothing of it is ever
// unloaded: pointers into it may live in static tables).
class SharedLibrary {
 public:
  // `needed_for` says what the user asked for that needs it ("writing a video"). Throws
  // SharedLibraryError of `kind` naming `soname` and the loader's reason.
  SharedLibrary(const char* soname, const char* needed_for, ErrorKind kind);

  // The address of `name`, cast to the function pointer type F. Throws SharedLibraryError
  // naming the library and the function.
  template <class F>
  void bind(F& function, const char* name) const {
    function = reinterpret_cast<F>(address_of(name));
  }

  const std::string& soname() const { return soname_; }

 private:
  void* address_of(const char* name) const;

  std::string soname_, needed_for_;
  ErrorKind kind_;
  void* handle_ = nullptr;
};

}  // namespace a3d
