// Writes the made-up figures the fingers tests rig (tests/synthetic_meshes.h,
// make_fingered_figure), for the measurements in docs/algorithm.md ("6b. Fingers"):
//
//   make_fingered_figure SPREAD.off MITTENS.off
#include "engine/error.h"
#include "engine/mesh_io.h"
#include "tests/synthetic_meshes.h"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_fingered_figure SPREAD.off MITTENS.off\n");
    return 1;
  }
  try {
    a3d::write_mesh(argv[1], a3d::test::make_fingered_figure(false));
    a3d::write_mesh(argv[2], a3d::test::make_fingered_figure(true));
  } catch (const std::exception& error) {
    std::fprintf(stderr, "make_fingered_figure: %s\n", error.what());
    return 3;
  }
  return 0;
}
