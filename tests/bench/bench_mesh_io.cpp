// Times Animate3D's mesh readers against OpenMesh's on every shared mesh and prints a
// Markdown table. Usage: bench_mesh_io [shared dir or meshes dir]
//
// "ours raw" is read_raw_mesh (file to RawMesh); "ours with halfedge" is load_mesh, which
// also builds the OpenMesh TriMesh and its normals. OpenMesh's read_mesh fills the same
// TriMesh type without normals, so the ratio (OpenMesh / ours with halfedge) is, if
// anything, unfair to us.
#include "engine/loaded_mesh.h"
#include "engine/mesh_io.h"
#include "engine/stopwatch.h"
#include "tests/bench/bench_support.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

constexpr int kRuns = 7;

std::string two_decimals(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", value);
  return text;
}

// One table row: our two readers and OpenMesh's on `file`, shown as `label`.
void print_row(const std::filesystem::path& file, const std::string& label) {
  try {
    a3d::MeshWarnings warnings;
    const a3d::RawMesh probe = a3d::read_raw_mesh(file, warnings);
    const double raw_ms = a3d::bench::median_ms(kRuns, [&] {
      a3d::MeshWarnings ignored;
      a3d::read_raw_mesh(file, ignored);
    });
    const double loaded_ms = a3d::bench::median_ms(kRuns, [&] { a3d::load_mesh(file); });
    OpenMesh::IO::Options options;
    if (!probe.colors.empty()) options += OpenMesh::IO::Options::VertexColor;
    bool peer_ok = true;
    const double peer_ms = a3d::bench::median_ms(kRuns, [&] {
      a3d::TriMesh mesh;
      OpenMesh::IO::Options used = options;
      peer_ok = OpenMesh::IO::read_mesh(mesh, file.string(), used) && peer_ok;
    });
    std::printf("| %s | %zu | %zu | %.2f | %.2f | %s | %s |\n", label.c_str(),
                probe.positions.size(), probe.triangles.size(), raw_ms, loaded_ms,
                peer_ok ? two_decimals(peer_ms).c_str() : "failed",
                peer_ok ? (two_decimals(peer_ms / loaded_ms) + "x").c_str() : "-");
  } catch (const std::exception& error) {
    std::printf("| %s | - | - | %s | | | |\n", label.c_str(), error.what());
  }
}

// The shared meshes are all OFF; the largest, saved as OBJ, times the OBJ reader too.
void print_obj_row(const std::vector<std::filesystem::path>& files) {
  const auto largest =
      std::max_element(files.begin(), files.end(), [](const auto& a, const auto& b) {
        return std::filesystem::file_size(a) < std::filesystem::file_size(b);
      });
  const std::filesystem::path obj = std::filesystem::temp_directory_path() /
                                    ("bench_mesh_io-" + largest->stem().string() + ".obj");
  a3d::MeshWarnings warnings;
  a3d::write_mesh(obj, a3d::read_raw_mesh(*largest, warnings));
  print_row(obj,
            largest->stem().string() + ".obj (" + largest->filename().string() + " saved as OBJ)");
  std::filesystem::remove(obj);
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = a3d::bench::meshes_dir(argc > 1 ? argv[1] : "");
  const std::vector<std::filesystem::path> files = a3d::bench::mesh_files(dir);
  if (files.empty()) {
    std::fprintf(stderr, "bench_mesh_io: no .off or .obj files in %s\n", dir.c_str());
    return 1;
  }
  std::printf("Median of %d runs, milliseconds, meshes from %s\n\n", kRuns, dir.c_str());
  std::printf(
      "| mesh | vertices | faces | ours raw ms | ours with halfedge ms | OpenMesh ms | "
      "ratio OpenMesh/ours |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
  for (const std::filesystem::path& file : files) print_row(file, file.filename().string());
  print_obj_row(files);
  std::printf(
      "\nratio = OpenMesh / ours with halfedge; ours with halfedge also computes normals.\n");
  return 0;
}
