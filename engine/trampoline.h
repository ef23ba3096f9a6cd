// Functions of a library that is loaded on first use but called by name from code we do not
// own (ImGui's GLFW backend) or by many files (every gl* call of the renderer): for each name,
// a trampoline of that name is defined here, one indirect jump through a pointer that the
// library's loader sets with SharedLibrary::bind. The jump keeps whatever arguments the
// caller passed, so no signature is written out, and the callers compile against the
// library's own header unchanged. Before the loader has run, each pointer leads to
// a3d_library_not_loaded, which says so and exits with the internal-error code: a call that
// reaches a library nobody loaded is a bug, never a crash at address zero.
//
// A3D_TRAMPOLINE(name) at namespace scope in one .cpp file defines `name` and its pointer
// `a3d_trampoline_name`; A3D_TRAMPOLINE_POINTER(name) names the pointer for bind.
#pragma once

extern "C" [[noreturn]] void a3d_library_not_loaded();

using A3dTrampolineTarget = void (*)();

// clang-format off
#if defined(__x86_64__)
#define A3D_TRAMPOLINE_JUMP(name) "jmp *a3d_trampoline_" #name "(%rip)\n"
#elif defined(__aarch64__)
#define A3D_TRAMPOLINE_JUMP(name)                        \
  "adrp x16, a3d_trampoline_" #name "\n"                \
  "ldr x16, [x16, :lo12:a3d_trampoline_" #name "]\n"    \
  "br x16\n"
#else
#error "trampolines are written for x86-64 and AArch64"
#endif

#define A3D_TRAMPOLINE_POINTER(name) a3d_trampoline_##name

// push/popsection: the compiler's own idea of the current section stays true.
#define A3D_TRAMPOLINE(name)                                                                  \
  extern "C" __attribute__((visibility("hidden"))) A3dTrampolineTarget a3d_trampoline_##name; \
  A3dTrampolineTarget a3d_trampoline_##name = &a3d_library_not_loaded;                        \
  asm(".pushsection .text\n"                                                                  \
      ".globl " #name "\n"                                                                    \
      ".type " #name ", %function\n"                                                          \
      #name ":\n"                                                                             \
      A3D_TRAMPOLINE_JUMP(name)                                                               \
      ".size " #name ", .-" #name "\n"                                                        \
      ".popsection\n");
// clang-format on

// Binds every trampoline of the X-macro list FUNCTIONS to `library` (a SharedLibrary): all
// found first, then all set, so a missing function (which throws) leaves every one as it was.
#define A3D_BIND_TRAMPOLINES(library, FUNCTIONS)                      \
  do {                                                                \
    const auto& library_ = (library);                                 \
    A3dTrampolineTarget found_[] = {FUNCTIONS(A3D_TRAMPOLINE_SLOT_)}; \
    int next_ = 0;                                                    \
    FUNCTIONS(A3D_TRAMPOLINE_FIND_)                                   \
    next_ = 0;                                                        \
    FUNCTIONS(A3D_TRAMPOLINE_SET_)                                    \
  } while (false)
#define A3D_TRAMPOLINE_SLOT_(name) nullptr,
#define A3D_TRAMPOLINE_FIND_(name) library_.bind(found_[next_++], #name);
#define A3D_TRAMPOLINE_SET_(name) A3D_TRAMPOLINE_POINTER(name) = found_[next_++];
