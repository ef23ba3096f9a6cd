// animate3d: the command line and, for `open` or no command, the window.
#include "app/cli/cli.h"
#include "app/gui/application.h"
#include "app/gui/render_command.h"

#include <malloc.h>

#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

namespace {

// The bundled assets sit beside the executable: bin/../share/animate3d/assets.
std::filesystem::path bundled_assets() {
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::filesystem::path bin =
      error ? std::filesystem::current_path() : executable.parent_path();
  return bin.parent_path() / "share" / "animate3d" / "assets";
}

// What ends the program when nothing else could: an exception no one caught (one escaping a
// worker thread included), or std::terminate called outright. Says so, and exits with the
// internal-error code instead of aborting with a core dump.
[[noreturn]] void on_terminate() {
  std::cerr << "animate3d: internal error: ";
  if (const std::exception_ptr current = std::current_exception()) {
    try {
      std::rethrow_exception(current);
    } catch (const std::exception& error) {
      std::cerr << error.what();
    } catch (...) {
      std::cerr << "an exception of unknown type";
    }
  } else {
    std::cerr << "terminated";
  }
  std::cerr << std::endl;
  std::_Exit(a3d::kExitInternal);
}

int run(const std::vector<std::string>& args) {
  const a3d::CommandLineOutcome outcome =
      a3d::run_command_line(args, std::cout, std::cerr, a3d::run_render);
  if (const int* exit_code = std::get_if<int>(&outcome)) return *exit_code;
  return a3d::run_gui(std::get<a3d::GuiRequest>(outcome), a3d::sample_character(bundled_assets()));
}

// glibc gives every block over 128 KB its own mapping and returns it on free, so each of the
// large arrays a million-face mesh passes through (positions, triangles, crossings, weights
// per vertex) was faulted in page by page again: a fifth of a rig's CPU time on the 1.3M-face
// armadillo went to page faults. Kept in the heap, freed blocks serve the next array.
void keep_freed_memory_for_reuse() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace

int main(int argc, char** argv) {
  keep_freed_memory_for_reuse();
  std::set_terminate(on_terminate);
  // The last resort: the commands report every error they expect; anything else is a bug.
  try {
    return run(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const std::exception& error) {
    std::cerr << "animate3d: internal error: " << error.what() << '\n';
  } catch (...) {
    std::cerr << "animate3d: internal error: an exception of unknown type\n";
  }
  return a3d::kExitInternal;
}
