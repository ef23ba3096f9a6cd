#include "engine/shared_library.h"

#include "engine/trampoline.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>

namespace a3d {

SharedLibrary::SharedLibrary(const char* soname, const char* needed_for, ErrorKind kind)
    : soname_(soname), needed_for_(needed_for), kind_(kind) {
  // RTLD_LOCAL keeps its symbols out of the global scope: another copy of a library that
  // exports the same names (libpq, a second FFmpeg) cannot capture them.
  handle_ = dlopen(soname, RTLD_NOW | RTLD_LOCAL);
  if (!handle_) {
    const char* reason = dlerror();
    throw SharedLibraryError(kind_, "cannot load " + soname_ + ", which " + needed_for_ +
                                        " needs: " + (reason ? reason : "not found") +
                                        " (is its package installed?)");
  }
}

void* SharedLibrary::address_of(const char* name) const {
  dlerror();
  void* address = dlsym(handle_, name);
  if (!address)
    throw SharedLibraryError(kind_, soname_ + " has no function " + name + ", which " +
                                        needed_for_ + " needs (another version of the library?)");
  return address;
}

}  // namespace a3d

extern "C" [[noreturn]] void a3d_library_not_loaded() {
  // No stream, no allocation: whatever state the caller is in, this still gets out.
  static constexpr char kMessage[] =
      "animate3d: internal error: a function of a library loaded on first use was called "
      "before the library was loaded\n";
  [[maybe_unused]] const auto written = ::write(2, kMessage, sizeof kMessage - 1);
  std::_Exit(4);
}
