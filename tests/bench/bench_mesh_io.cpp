// Times Animate3D's mesh readers against OpenMesh's on every shared mesh and prints a
// Markdown table. Usage: bench_mesh_io [shared dir or meshes dir]
//
// "ours raw" is read_raw_mesh (file to RawMesh); "ours with halfedge" is load_mesh, which
// also builds the OpenMesh TriMesh and its normals. OpenMesh's read_mesh fills the same
// TriMesh type without normals, so the ratio (OpenMesh / ours with halfedge) is, if
// anything, unfair to us.
#include "engine/file_io.h"
#include "engine/loaded_mesh.h"
#include "engine/mesh_io.h"
#include "engine/stopwatch.h"
#include "tests/bench/bench_support.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <glm/common.hpp>
#include <glm/vec3.hpp>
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

// The mesh as a textured exporter writes it: a vt (a planar projection) and a vn (its
// normal) per vertex, v/t/n corners and one material, which times the reader with its look
// (parse_obj_scene: texture coordinates, normals, a source mesh; no .mtl beside it).
void print_textured_obj_row(const std::filesystem::path& source) {
  const a3d::LoadedMesh loaded = a3d::load_mesh(source);
  const a3d::RawMesh& raw = loaded.raw;
  const a3d::BoundingBox box = a3d::compute_bounding_box(raw.positions);
  std::vector<glm::vec3> normals(raw.positions.size(), glm::vec3(0.0f));
  for (const auto vertex : loaded.mesh.vertices()) {
    const auto& n = loaded.mesh.normal(vertex);
    normals[std::size_t(loaded.raw_vertex_of[std::size_t(vertex.idx())])] = {n[0], n[1], n[2]};
  }
  std::string text = "mtllib " + source.stem().string() + ".mtl\n";
  char line[160];
  for (const glm::vec3& p : raw.positions) {
    std::snprintf(line, sizeof line, "v %.6g %.6g %.6g\n", p.x, p.y, p.z);
    text += line;
  }
  for (const glm::vec3& p : raw.positions) {
    const glm::vec3 uv = (p - box.min) / glm::max(box.size(), glm::vec3(1e-6f));
    std::snprintf(line, sizeof line, "vt %.6f %.6f\n", uv.x, uv.y);
    text += line;
  }
  for (const glm::vec3& n : normals) {
    std::snprintf(line, sizeof line, "vn %.6f %.6f %.6f\n", n.x, n.y, n.z);
    text += line;
  }
  text += "usemtl skin\n";
  for (const std::array<int, 3>& t : raw.triangles) {
    std::snprintf(line, sizeof line, "f %d/%d/%d %d/%d/%d %d/%d/%d\n", t[0] + 1, t[0] + 1, t[0] + 1,
                  t[1] + 1, t[1] + 1, t[1] + 1, t[2] + 1, t[2] + 1, t[2] + 1);
    text += line;
  }
  const std::filesystem::path obj = std::filesystem::temp_directory_path() /
                                    ("bench_mesh_io-" + source.stem().string() + "-textured.obj");
  const std::filesystem::path mtl = obj.parent_path() / (source.stem().string() + ".mtl");
  a3d::write_file_atomically(obj, text);
  a3d::write_file_atomically(mtl, "newmtl skin\nKd 0.8 0.6 0.5\nNs 10\n");
  print_row(obj, source.stem().string() + "-textured.obj (vt, vn, usemtl)");
  std::filesystem::remove(obj);
  std::filesystem::remove(mtl);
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
  print_textured_obj_row(*largest);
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
