// animate3d: the command line and, for `open` or no command, the window.
#include "app/cli.h"
#include "app/gui/application.h"
#include "app/gui/render_command.h"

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

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const a3d::CommandLineOutcome outcome = a3d::run_command_line(args, std::cout, std::cerr);
  if (const int* exit_code = std::get_if<int>(&outcome)) return *exit_code;
  if (const auto* render = std::get_if<a3d::RenderRequest>(&outcome)) return a3d::run_render(*render);
  return a3d::run_gui(std::get<a3d::GuiRequest>(outcome), a3d::sample_character(bundled_assets()));
}
