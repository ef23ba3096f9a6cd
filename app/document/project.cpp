#include "app/document/project.h"

#include "animation/clip_io.h"
#include "engine/file_io.h"
#include "engine/lowercase.h"
#include "engine/mesh_io.h"
#include "engine/mesh_side_files.h"
#include "engine/text_file.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/weights_io.h"

#include <nlohmann/json.hpp>

#include <unistd.h>
#include <algorithm>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>

namespace a3d {
namespace {

constexpr const char* kManifest = "manifest.json";

void fnv1a(std::uint64_t& hash, std::string_view bytes) {
  for (const char c : bytes) {
    hash ^= std::uint8_t(c);
    hash *= 1099511628211ull;
  }
}

// "mesh-<hash>" for the mesh's bytes and its side files (names and bytes): the same mesh
// keeps its file or folder from save to save. Without side files the hash is that of the
// bytes alone, as packages have always named it.
std::string content_stem(const Project& project) {
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a
  fnv1a(hash, project.mesh_bytes);
  for (const ProjectSideFile& side : project.mesh_side_files) {
    fnv1a(hash, std::string(1, '\0') + side.name + '\0' + std::to_string(side.bytes.size()));
    fnv1a(hash, side.bytes);
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return std::string("mesh-") + text;
}

bool readable_extension(const std::string& name) {
  const std::string extension = lowercase(std::filesystem::path(name).extension().string());
  const std::vector<std::string>& known = mesh_file_extensions();
  return std::find(known.begin(), known.end(), extension) != known.end();
}

// The mesh's name in the package: the copy keeps its format's extension, which is how it is
// read back.
std::string content_name(const Project& project) {
  const std::string extension =
      lowercase(std::filesystem::path(project.mesh_name).extension().string());
  return content_stem(project) + (readable_extension(project.mesh_name) ? extension : ".off");
}

// Writes the mesh and its side files into `folder` of the package: all of it under a
// temporary name first, then one rename, so the folder is whole whenever it exists.
void write_mesh_folder(const std::filesystem::path& package, const std::string& folder,
                       const std::string& inner_name, const Project& project) {
  const std::filesystem::path temporary = package / (folder + ".tmp-" + std::to_string(::getpid()));
  std::error_code error;
  std::filesystem::remove_all(temporary, error);
  try {
    std::filesystem::create_directories(temporary);
    write_file_atomically(temporary / inner_name, project.mesh_bytes);
    for (const ProjectSideFile& side : project.mesh_side_files) {
      const std::filesystem::path file = temporary / side.name;
      std::filesystem::create_directories(file.parent_path());
      write_file_atomically(file, side.bytes);
    }
    std::filesystem::rename(temporary, package / folder);
  } catch (const std::filesystem::filesystem_error& failure) {
    std::filesystem::remove_all(temporary, error);
    throw FileError(package / folder,
                    "cannot write the mesh's folder: " + failure.code().message());
  } catch (const FileError&) {
    std::filesystem::remove_all(temporary, error);
    throw;
  }
}

bool is_folder_mesh(const std::string& mesh_file) {
  return mesh_file.find('/') != std::string::npos;
}

ImportedScene parse_mesh_bytes(const std::string& bytes, const std::filesystem::path& file) {
  MeshWarnings warnings;
  const std::vector<std::string>& known = mesh_file_extensions();
  if (std::find(known.begin(), known.end(), lowercase(file.extension().string())) == known.end())
    return {parse_off(bytes, file, warnings), {}, std::nullopt, {}};
  return parse_mesh_file(bytes, file, warnings);
}

nlohmann::ordered_json render_json(const RenderSettings& r) {
  return {{"width", r.video.width},
          {"height", r.video.height},
          {"frame_rate", r.video.frame_rate},
          {"codec", r.video.codec},
          {"quality", r.video.quality},
          {"first_frame", r.first_frame},
          {"last_frame", r.last_frame},
          {"skeleton", r.draw_skeleton},
          {"method", r.dual_quaternion ? "dqs" : "lbs"}};
}

// Numbers are checked before they are converted: nlohmann's get<int>() turns 1e42 into an int
// with undefined behaviour and 2^40 into whatever it wraps to; get<float>() turns 1e300 into
// infinity.
int whole_number(const nlohmann::json& j, const char* key) {
  const nlohmann::json& value = j.at(key);
  if (value.is_number_unsigned() && value.get<std::uint64_t>() <= std::uint64_t(INT_MAX))
    return int(value.get<std::uint64_t>());
  if (value.is_number_integer() && !value.is_number_unsigned() &&
      value.get<std::int64_t>() >= INT_MIN && value.get<std::int64_t>() <= INT_MAX)
    return int(value.get<std::int64_t>());
  throw ProjectError(std::string(key) + " must be a whole number that fits an int, not " +
                     value.dump());
}

double finite_number(const nlohmann::json& value, const char* what) {
  if (!value.is_number() || !std::isfinite(value.get<double>()) ||
      std::abs(value.get<double>()) > double(FLT_MAX))
    throw ProjectError(std::string(what) + " must be a finite number, not " + value.dump());
  return value.get<double>();
}

RenderSettings render_from_json(const nlohmann::json& j) {
  RenderSettings r;
  r.video.width = whole_number(j, "width");
  r.video.height = whole_number(j, "height");
  r.video.frame_rate = finite_number(j.at("frame_rate"), "frame_rate");
  r.video.codec = j.at("codec").get<std::string>();
  r.video.quality = whole_number(j, "quality");
  r.first_frame = whole_number(j, "first_frame");
  r.last_frame = whole_number(j, "last_frame");
  r.draw_skeleton = j.at("skeleton").get<bool>();
  r.dual_quaternion = j.at("method").get<std::string>() == "dqs";
  return r;
}

// Which file holds what: read from the manifest, or guessed from the folder.
using Layout = ProjectManifest;

ProjectManifest manifest_from_json(const nlohmann::json& m) {
  if (m.at("format") != "animate3d_project")
    throw ProjectError("not an Animate3D project manifest");
  const int version = whole_number(m, "version");
  if (version < 1 || version > kProjectFormatVersion)
    throw ProjectError("project format version " + std::to_string(version) +
                       " is not supported (this build reads 1 to " +
                       std::to_string(kProjectFormatVersion) + ")");
  Layout layout;
  layout.generation = whole_number(m, "generation");
  layout.mesh_file = m.at("mesh").at("file").get<std::string>();
  layout.mesh_name = m.at("mesh").at("name").get<std::string>();
  for (const auto& side : m.at("mesh").value("side_files", nlohmann::json::array()))
    layout.mesh_side_files.push_back(side.get<std::string>());
  if (m.contains("skeleton")) layout.skeleton_file = m.at("skeleton").get<std::string>();
  if (m.contains("weights")) layout.weights_file = m.at("weights").get<std::string>();
  for (const auto& clip : m.value("clips", nlohmann::json::array()))
    layout.clips.push_back(
        {clip.at("name").get<std::string>(), clip.at("file").get<std::string>()});
  if (m.contains("render")) layout.render = render_from_json(m.at("render"));
  if (m.contains("camera")) {
    const auto& c = m.at("camera");
    CameraPose pose;
    for (int axis = 0; axis < 3; ++axis)
      pose.target[axis] = float(finite_number(c.at("target").at(std::size_t(axis)), "target"));
    pose.distance = float(finite_number(c.at("distance"), "distance"));
    pose.yaw = float(finite_number(c.at("yaw"), "yaw"));
    pose.pitch = float(finite_number(c.at("pitch"), "pitch"));
    layout.camera = pose;
  }
  if (m.contains("up_axis")) {
    layout.up_axis = parse_up_axis(m.at("up_axis").get<std::string>());
    if (!layout.up_axis) throw ProjectError("up_axis must be \"y\" or \"z\"");
  }
  if (m.contains("template")) {
    layout.rig_template = parse_rig_template(m.at("template").get<std::string>());
    if (!layout.rig_template)
      throw ProjectError(
          "template must be \"mixamo\", \"unreal\", \"unity\", \"vrm\" or \"rigify\"");
  }
  // Names are plain file names inside the package: a manifest cannot point elsewhere.
  auto plain = [](const std::string& name) {
    return name.empty() || (name.find('/') == std::string::npos && name != "." && name != "..");
  };
  // The mesh is a plain name, or NAME inside a mesh-<hash> folder with its side files.
  const std::size_t slash = layout.mesh_file.find('/');
  const bool mesh_ok = slash == std::string::npos ? plain(layout.mesh_file)
                                                  : layout.mesh_file.rfind("mesh-", 0) == 0 &&
                                                        plain(layout.mesh_file.substr(0, slash)) &&
                                                        plain(layout.mesh_file.substr(slash + 1)) &&
                                                        slash + 1 < layout.mesh_file.size();
  bool ok = mesh_ok && plain(layout.skeleton_file) && plain(layout.weights_file);
  for (const std::string& side : layout.mesh_side_files) ok = ok && is_inside_name(side);
  for (const auto& [name, file] : layout.clips) ok = ok && plain(file) && !file.empty();
  if (!ok || layout.mesh_file.empty())
    throw ProjectError("the manifest names a file outside the package");
  return layout;
}

Layout layout_from_manifest(const std::filesystem::path& package) {
  const std::filesystem::path file = package / kManifest;
  std::string text;
  try {
    text = read_file(file);
  } catch (const FileError& error) {
    throw ProjectError(located_message(file, 0, error.problem()));
  }
  return parse_project_manifest(text, file);
}

// The generation number in "kind-<g>..." file names, or -1.
int generation_of(const std::string& name, const std::string& kind) {
  if (name.rfind(kind + "-", 0) != 0) return -1;
  try {
    return std::stoi(name.substr(kind.size() + 1));
  } catch (const std::exception&) {
    return -1;
  }
}

// Without a usable manifest: the newest generation that has a skeleton, its weights and clips.
Layout layout_from_folder(const std::filesystem::path& package) {
  Layout layout;
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(package, error))
    if (entry.is_regular_file()) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  for (const std::string& name : names)
    if (name.rfind("mesh-", 0) == 0 && name.find(".tmp-") == std::string::npos) {
      layout.mesh_file = name;
      layout.mesh_name = name;
    }
  // A mesh with side files: the mesh file at the top of its folder.
  for (const auto& entry : std::filesystem::directory_iterator(package, error)) {
    const std::string folder = entry.path().filename().string();
    if (!entry.is_directory() || folder.rfind("mesh-", 0) != 0 ||
        folder.find(".tmp-") != std::string::npos || !layout.mesh_file.empty())
      continue;
    std::error_code inner_error;
    for (const auto& inner : std::filesystem::directory_iterator(entry.path(), inner_error)) {
      const std::string name = inner.path().filename().string();
      if (inner.is_regular_file() && readable_extension(name)) {
        layout.mesh_file = folder + "/" + name;
        layout.mesh_name = name;
      }
    }
  }
  int newest = -1;
  for (const std::string& name : names)
    if (name.size() > 5 && name.find(".tmp-") == std::string::npos &&
        name.substr(name.size() - 5) == ".skel")
      newest = std::max(newest, generation_of(name, "skeleton"));
  layout.generation = newest;
  if (newest >= 0) {
    const std::string g = std::to_string(newest);
    layout.skeleton_file = "skeleton-" + g + ".skel";
    if (std::filesystem::exists(package / ("weights-" + g + ".weights")))
      layout.weights_file = "weights-" + g + ".weights";
    for (const std::string& name : names)
      if (name.rfind("clip-" + g + "-", 0) == 0 && name.find(".tmp-") == std::string::npos)
        layout.clips.push_back({std::filesystem::path(name).stem().string(), name});
  }
  return layout;
}

}  // namespace

ProjectManifest parse_project_manifest(std::string_view text, const std::filesystem::path& file) {
  try {
    return manifest_from_json(nlohmann::json::parse(text));
  } catch (const nlohmann::json::exception& error) {
    throw ProjectError(located_message(file, 0, error.what()));
  } catch (const ProjectError& error) {
    throw ProjectError(located_message(file, 0, error.what()));
  }
}

std::string unique_clip_name(const std::vector<std::string>& taken, const std::string& wanted) {
  const std::string base = wanted.empty() ? std::string("clip") : wanted;
  auto free = [&](const std::string& name) {
    return std::find(taken.begin(), taken.end(), name) == taken.end();
  };
  if (free(base)) return base;
  for (int n = 2;; ++n)
    if (std::string name = base + " " + std::to_string(n); free(name)) return name;
}

bool is_project_path(const std::filesystem::path& path) {
  std::string text = path.string();
  while (!text.empty() && text.back() == '/') text.pop_back();
  return lowercase(std::filesystem::path(text).extension().string()) == kProjectExtension;
}

std::vector<ProjectSideFile> read_mesh_side_files(const std::filesystem::path& mesh_file,
                                                  std::string_view mesh_bytes,
                                                  MeshWarnings* warnings) {
  std::vector<ProjectSideFile> sides;
  const SideFileReader beside = side_files_beside(mesh_file);
  const std::string mesh_name = mesh_file.filename().string();
  for (const std::string& name : mesh_side_file_names(mesh_bytes, mesh_file, beside)) {
    if (!is_inside_name(name) || name == mesh_name) {
      if (warnings)
        warnings->push_back(located_message(mesh_file, 0,
                                            "'" + name +
                                                "' lies outside the mesh's folder and is not "
                                                "copied into the project"));
      continue;
    }
    std::optional<std::string> bytes = beside(name);
    if (!bytes) {
      if (warnings)
        warnings->push_back(located_message(
            mesh_file, 0,
            "'" + name + "' is not beside the file; the project is saved without it"));
      continue;
    }
    sides.push_back({name, std::move(*bytes)});
  }
  return sides;
}

Project project_from_mesh(const std::filesystem::path& mesh_file, MeshWarnings* warnings) {
  Project project;
  try {
    project.mesh_bytes = read_file(mesh_file);
  } catch (const FileError& error) {
    throw MeshReadError(mesh_file, 0, error.problem());
  }
  project.mesh_name = mesh_file.filename().string();
  project.mesh_side_files = read_mesh_side_files(mesh_file, project.mesh_bytes, warnings);
  // Refuses what cannot be opened later: a mesh with side files is read as the package will
  // read it, from its folder with them beside it.
  if (project.mesh_side_files.empty()) {
    parse_mesh_bytes(project.mesh_bytes, mesh_file);
  } else {
    MeshWarnings ignored;
    read_mesh_file(mesh_file, ignored);
  }
  return project;
}

void save_project(const std::filesystem::path& package, const Project& project) {
  std::error_code error;
  std::filesystem::create_directories(package, error);
  if (error) throw FileError(package, "cannot create the project folder: " + error.message());
  int generation = 0;
  try {
    generation = layout_from_manifest(package).generation;
  } catch (const std::exception&) {
    generation = std::max(0, layout_from_folder(package).generation);
  }
  ++generation;
  const std::string g = std::to_string(generation);

  nlohmann::ordered_json manifest = {{"format", "animate3d_project"},
                                     {"version", kProjectFormatVersion},
                                     {"generation", generation}};
  std::set<std::string> keep = {kManifest};
  if (project.mesh_side_files.empty()) {
    const std::string mesh_file = content_name(project);
    if (!std::filesystem::exists(package / mesh_file))
      write_file_atomically(package / mesh_file, project.mesh_bytes);
    manifest["mesh"] = {{"file", mesh_file}, {"name", project.mesh_name}};
    keep.insert(mesh_file);
  } else {
    // The mesh under its own name, so that the names its side files are given by resolve.
    const std::string folder = content_stem(project);
    std::string inner = std::filesystem::path(project.mesh_name).filename().string();
    if (!readable_extension(inner) || inner == "." || inner == "..") inner = "mesh.off";
    nlohmann::ordered_json sides = nlohmann::ordered_json::array();
    for (const ProjectSideFile& side : project.mesh_side_files) {
      if (!is_inside_name(side.name) || side.name == inner)
        throw FileError(package, "cannot save the mesh's side file '" + side.name +
                                     "': its name leaves the mesh's folder");
      sides.push_back(side.name);
    }
    if (!std::filesystem::is_directory(package / folder))
      write_mesh_folder(package, folder, inner, project);
    manifest["mesh"] = {
        {"file", folder + "/" + inner}, {"name", project.mesh_name}, {"side_files", sides}};
    keep.insert(folder);
  }
  if (project.skeleton) {
    const std::string file = "skeleton-" + g + ".skel";
    write_skeleton(package / file, *project.skeleton);
    manifest["skeleton"] = file;
    keep.insert(file);
    if (project.weights) {
      const std::string weights = "weights-" + g + ".weights";
      write_skin_weights(package / weights, *project.weights, *project.skeleton);
      manifest["weights"] = weights;
      keep.insert(weights);
    }
  }
  nlohmann::ordered_json clips = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < project.clips.size(); ++i) {
    const std::string file = "clip-" + g + "-" + std::to_string(i) + ".a3d";
    write_clip(package / file, project.clips[i].clip, ClipFileKind::kKeyFrames);
    clips.push_back({{"name", project.clips[i].name}, {"file", file}});
    keep.insert(file);
  }
  manifest["clips"] = clips;
  manifest["render"] = render_json(project.render);
  if (project.camera) {
    const CameraPose& c = *project.camera;
    manifest["camera"] = {{"target", {c.target.x, c.target.y, c.target.z}},
                          {"distance", c.distance},
                          {"yaw", c.yaw},
                          {"pitch", c.pitch}};
  }
  if (project.up_axis) manifest["up_axis"] = up_axis_name(*project.up_axis);
  if (project.rig_template) manifest["template"] = rig_template_name(*project.rig_template);
  // The switch: before this rename the previous save is the package, after it this one.
  write_file_atomically(package / kManifest, manifest.dump(2) + "\n");

  for (const auto& entry : std::filesystem::directory_iterator(package, error)) {
    const std::string name = entry.path().filename().string();
    const bool ours = name.rfind("mesh-", 0) == 0 || name.rfind("skeleton-", 0) == 0 ||
                      name.rfind("weights-", 0) == 0 || name.rfind("clip-", 0) == 0 ||
                      name.rfind(std::string(kManifest) + ".tmp-", 0) == 0;
    if (ours && !keep.count(name)) std::filesystem::remove_all(entry.path(), error);
  }
}

LoadedProject load_project(const std::filesystem::path& package) {
  LoadedProject loaded;
  if (!std::filesystem::is_directory(package))
    throw ProjectError(package.string() + ": not a project folder");
  Layout layout;
  try {
    layout = layout_from_manifest(package);
  } catch (const ProjectError& error) {
    loaded.problems.push_back(std::string(error.what()) +
                              "; opened the newest files found in the folder instead");
    layout = layout_from_folder(package);
  }
  if (layout.mesh_file.empty())
    throw ProjectError(package.string() + ": the package holds no mesh");
  Project& project = loaded.project;
  project.mesh_name = layout.mesh_name;
  try {
    project.mesh_bytes = read_file(package / layout.mesh_file);
    ImportedScene scene;
    if (is_folder_mesh(layout.mesh_file)) {
      // Read where it lies, so that its buffers and textures are found beside it.
      const std::filesystem::path folder = (package / layout.mesh_file).parent_path();
      for (const std::string& name : layout.mesh_side_files) {
        try {
          project.mesh_side_files.push_back({name, read_file(folder / name)});
        } catch (const FileError& error) {
          loaded.problems.push_back(error.what() + std::string("; the mesh opens without it"));
        }
      }
      MeshWarnings warnings;
      scene = read_mesh_file(package / layout.mesh_file, warnings);
    } else {
      scene = parse_mesh_bytes(project.mesh_bytes, package / layout.mesh_file);
    }
    loaded.mesh = std::move(scene.mesh);
    loaded.look = std::move(scene.look);
    loaded.file_skeleton = std::move(scene.skeleton);
    loaded.file_up_axis = std::move(scene.file_up_axis);
  } catch (const std::exception& error) {
    throw ProjectError(std::string("cannot open the project's mesh: ") + error.what());
  }
  if (!layout.skeleton_file.empty()) {
    try {
      project.skeleton = read_skeleton(package / layout.skeleton_file);
    } catch (const std::exception& error) {
      loaded.problems.push_back(std::string(error.what()) +
                                "; the project opens without its skeleton");
    }
  }
  if (!layout.weights_file.empty()) {
    if (!project.skeleton) {
      loaded.problems.push_back((package / layout.weights_file).string() +
                                ": left out, the skeleton it belongs to is missing");
    } else {
      try {
        SkinWeights weights = read_skin_weights(package / layout.weights_file, *project.skeleton);
        std::string problem =
            check_skin_weights(weights, *project.skeleton, loaded.mesh.positions.size());
        if (!problem.empty() && !loaded.look.empty() &&
            lowercase(std::filesystem::path(layout.mesh_file).extension().string()) == ".obj") {
          // Saved before OBJ kept its looks: the weights follow the file's own vertex order.
          MeshWarnings ignored;
          RawMesh plain = parse_obj(project.mesh_bytes, package / layout.mesh_file, ignored);
          if (check_skin_weights(weights, *project.skeleton, plain.positions.size()).empty()) {
            loaded.mesh = std::move(plain);
            loaded.look = {};
            problem.clear();
            loaded.problems.push_back(
                (package / layout.weights_file).string() +
                ": saved for the OBJ's own vertex order, before its textures were read; the "
                "mesh opens in that order without its materials (save again after rigging anew "
                "to see them)");
          }
        }
        if (!problem.empty())
          throw ProjectError((package / layout.weights_file).string() + ": " + problem);
        project.weights = std::move(weights);
      } catch (const std::exception& error) {
        loaded.problems.push_back(std::string(error.what()) +
                                  "; the project opens without weights");
      }
    }
  }
  for (const auto& [name, file] : layout.clips) {
    try {
      project.clips.push_back({name, read_clip(package / file)});
    } catch (const std::exception& error) {
      loaded.problems.push_back(std::string(error.what()) + "; clip '" + name + "' is left out");
    }
  }
  if (layout.render) project.render = *layout.render;
  project.camera = layout.camera;
  project.up_axis = layout.up_axis;
  project.rig_template = layout.rig_template;
  return loaded;
}

}  // namespace a3d
