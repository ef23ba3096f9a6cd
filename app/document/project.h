// Project packages: a NAME.a3dproj folder with everything a piece of work needs (thesis 5.1:
// "a full package of animation, skeleton, mesh, weights linked to a project file").
//
//   manifest.json        what the package holds and which file holds it (docs/formats.md)
//   mesh-<hash>.<ext>    the user's mesh, copied in byte for byte (their file is never written)
//   mesh-<hash>/NAME.<ext> and its side files at their relative paths, for a mesh that has
//                        side files (a .gltf's buffers and images, an OBJ's .mtl and images;
//                        mesh_side_files.h); the hash covers them all
//   skeleton-<g>.skel, weights-<g>.weights, clip-<g>-<i>.a3d   generation g of the save
//
// A save never changes a file the current manifest names: it writes the new generation's
// files under new names (each atomically), then replaces manifest.json (atomically: that is
// the moment the package switches), then removes the files no manifest names. A crash at any
// point leaves the previous save or the new one, never a mix. The mesh keeps its name while
// its bytes do not change; a mesh folder is written whole under a temporary name and renamed.
//
// Loading opens what it can: a missing or damaged part is listed in `problems` and left out;
// with a damaged manifest the newest complete generation of files in the folder is used.
// Only a package without a readable mesh cannot be opened.
#pragma once

#include "animation/clip.h"
#include "engine/camera.h"
#include "engine/error.h"
#include "engine/media/video_encoder.h"
#include "engine/mesh_io.h"
#include "engine/raw_mesh.h"
#include "engine/up_axis.h"
#include "skeleton/rig_template.h"
#include "skeleton/skeleton.h"
#include "skeleton/skin_weights.h"

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace a3d {

constexpr int kProjectFormatVersion = 1;
constexpr const char* kProjectExtension = ".a3dproj";

struct ProjectClip {
  std::string name;
  Clip clip;
};

// `wanted` where no name in `taken` is it, else "wanted 2", "wanted 3", ...; empty becomes
// "clip". Clip names in a project are unique: they name its glTF animations.
std::string unique_clip_name(const std::vector<std::string>& taken, const std::string& wanted);

struct RenderSettings {
  VideoSettings video;
  int first_frame = 1;  // inclusive
  int last_frame = 48;
  bool draw_skeleton = false;
  bool dual_quaternion = false;  // skinning method
};

// A file beside the mesh that the mesh names (mesh_side_files.h).
struct ProjectSideFile {
  std::string name;   // relative to the mesh's folder, '/' between names, never ".."
  std::string bytes;  // unchanged
};

struct Project {
  std::string mesh_name;   // the file name it came from, e.g. "elephant.off"
  std::string mesh_bytes;  // that file's contents, unchanged
  std::vector<ProjectSideFile> mesh_side_files;
  std::optional<Skeleton> skeleton;
  std::optional<SkinWeights> weights;
  std::vector<ProjectClip> clips;
  RenderSettings render;
  std::optional<CameraPose> camera;  // in the view's Y-up frame (after the up axis's turn)
  // The up axis the user chose (View > Up Axis, --up); none: the file's, or the shape's guess.
  std::optional<UpAxis> up_axis;
  // The engine template the rig is conformed to (the Pipeline panel's, `--template`); none:
  // our own skeleton. Saved as the manifest's `template`; packages without it open as none.
  std::optional<RigTemplate> rig_template;
};

class ProjectError : public Error {
 public:
  explicit ProjectError(const std::string& what) : Error(ErrorKind::kBadInput, what) {}
};

// What manifest.json says: which file of the package holds what (plain names inside the
// package; empty when there is none), and the settings saved with them.
struct ProjectManifest {
  int generation = 0;
  std::string mesh_file, mesh_name;          // mesh_file: "mesh-<hash>.<ext>" or "mesh-<hash>/NAME"
  std::vector<std::string> mesh_side_files;  // relative to mesh_file's folder
  std::string skeleton_file, weights_file;
  std::vector<std::pair<std::string, std::string>> clips;  // name, file
  std::optional<RenderSettings> render;
  std::optional<CameraPose> camera;
  std::optional<UpAxis> up_axis;
  std::optional<RigTemplate> rig_template;
};

// Reads a manifest's text; `file` names it in messages. Anything malformed (not JSON, another
// format or version, a field missing or of the wrong type, a name outside the package) is a
// ProjectError "file: problem".
ProjectManifest parse_project_manifest(std::string_view text, const std::filesystem::path& file);

// A project from a mesh file (read, checked, copied into memory, with its side files).
// Side files that are missing or outside the mesh's folder are left out, each with a line in
// `warnings` when given. Throws MeshReadError.
Project project_from_mesh(const std::filesystem::path& mesh_file, MeshWarnings* warnings = nullptr);

// The side files `mesh_file` (its contents `mesh_bytes`) names, read from its folder; the same
// warnings as project_from_mesh.
std::vector<ProjectSideFile> read_mesh_side_files(const std::filesystem::path& mesh_file,
                                                  std::string_view mesh_bytes,
                                                  MeshWarnings* warnings = nullptr);

// Throws FileError (nothing changed on disk that the current manifest names).
void save_project(const std::filesystem::path& package, const Project& project);

struct LoadedProject {
  Project project;
  RawMesh mesh;                              // parsed from mesh_bytes
  MeshLook look;                             // its look, textures found in the package
  FileSkeleton file_skeleton;                // the artist's skeleton in mesh_bytes, if any
  std::optional<UpAxisChoice> file_up_axis;  // what mesh_bytes' format says, if anything
  std::vector<std::string> problems;         // what was missing or damaged, one sentence each
};

// Throws ProjectError when not even the mesh can be read.
LoadedProject load_project(const std::filesystem::path& package);

bool is_project_path(const std::filesystem::path& path);  // ends in .a3dproj

}  // namespace a3d
