// Our rigs against the artists' (docs/benchmarks.md, "Against the artist's skeleton"): the
// rigged characters of Debian's assimp-testmodels, imported at their rest pose, rigged by
// RigJob at its defaults, and compared with the skeleton the artist built into the file.
//
//   bench_artist [--models DIR] [--out DIR] > artist.md
//       DIR: assimp-testmodels' models folder (default /usr/share/assimp/models)
//       --out: per model <name>.artist.obj (the artist's skeleton as OBJ lines, in the
//              model's coordinates), <name>.skel and <name>.weights (ours), for
//              tests/bench/make_artist_pictures.sh
//   bench_artist --tile OUT.png LEFT.png RIGHT.png
//       the two pictures side by side, for make_artist_pictures.sh
//
// Figures (Markdown tables on stdout):
//   CD-J2J     RigNet's chamfer joint distance (skeleton_metrics.h) over the mesh's bounding-box
//              diagonal, against the artist's major joints (and against all of them)
//   tip recall the artist's limb tips with one of our end joints within 10% of the diagonal
//   joints     ours against the artist's major joints: fingers, toes, face, eye, jaw, hair,
//              twist, helper and end bones aside
//   inside     our joints inside the surface (exact winding number, engine/mesh_queries.h)
// Targets (the issue's): CD-J2J <= 4%, tip recall >= 90%, joints 0.5-1.5x the major joints.
#include "engine/image.h"
#include "engine/line_graph.h"
#include "engine/mesh_queries.h"
#include "engine/scene_import.h"
#include "skeleton/rig.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/skeleton_metrics.h"
#include "skeleton/weights_io.h"

#include <glm/mat3x3.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace a3d {
namespace {

constexpr double kCdJ2JTarget = 0.04;
constexpr double kTipRecallTarget = 0.90;
constexpr double kTipRadius = 0.10;  // of the diagonal
constexpr double kJointRatioLow = 0.5, kJointRatioHigh = 1.5;

// Where a model's artist skeleton comes from: its own file, or another file of the package
// holding the same mesh with the artist's bones, whose coordinates `to_model` maps onto the
// model's (checked: the mapped surfaces must coincide).
struct Reference {
  const char* file = nullptr;  // nullptr: the model's own file
  glm::dmat3 to_model{1.0};
};

struct ModelCase {
  const char* model;
  std::optional<Reference> reference;  // none: no file of the package has this model's bones
  std::vector<std::string> tips;
  std::vector<std::string> major;
  const char* note;
};

// The Wuson of Testwuson.X carries the artist's 38 bones; Wuson.ms3d (no bones) and
// WusonSMD.smd (one bone, `root`, at the origin) are the same surface in other axes.
// assimp reads DirectX files into right-handed axes by negating z, so the MilkShape copy is
// (x, y, -z) of the DirectX one and the SMD, Z up, is (x, z, y).
const glm::dmat3 kNegateZ{1, 0, 0, 0, 1, 0, 0, 0, -1};
const glm::dmat3 kSwapYZ{1, 0, 0, 0, 0, 1, 0, 1, 0};

// Tips and major joints, chosen from each file's bone names:
// - tips: per limb (hand, foot, head, tail) the last joint of its chain, the one farthest
//   from the root: the end of the finger chain for a hand, the toe for a foot, the highest
//   head joint;
// - major: the joints an animator poses the body with; left out are fingers and thumbs,
//   toes, the face (lips, jaw, mouth, eyes, eyelids, brows, cheeks, ears), hair, zero-length
//   helpers sitting on their parent, and bone tails (`_end`).
std::vector<ModelCase> model_cases() {
  const std::vector<std::string> wuson_major = {
      "Root",          "Spine_Back01",  "Spine_Back02",  "Spine_Back03",  "Pelvis",
      "Tail01",        "Tail02",        "Tail03",        "Tail04",        "Tail05",
      "Tail06",        "HindLeg_L_01",  "HindLeg_L_02",  "HindLeg_L_03",  "HindLeg_L_04",
      "HindLeg_R_01",  "HindLeg_R_02",  "HindLeg_R_03",  "HindLeg_R_04",  "Spine_Front01",
      "Spine_Front02", "Spine_Front03", "Spine_Front04", "Spine_Front05", "Neck",
      "ForeLeg_L_01",  "ForeLeg_L_02",  "ForeLeg_L_03",  "ForeLeg_L_04",  "ForeLeg_L_05",
      "ForeLeg_R_01",  "ForeLeg_R_02",  "ForeLeg_R_03",  "ForeLeg_R_04",  "ForeLeg_R_05"};
  // Four feet, the tail, and the snout (Mouth, the head's joint farthest forward); the ears
  // are face bones.
  const std::vector<std::string> wuson_tips = {"ForeLeg_L_05", "ForeLeg_R_05", "HindLeg_L_04",
                                               "HindLeg_R_04", "Tail06",       "Mouth"};
  return {
      {"X/BCN_Epileptic.X",
       Reference{},
       // Hands: the end of the finger chains; feet: the toes; head: the brow, its highest
       // joint (the head has no crown joint). The B_PTail chain is a ponytail, not a tail.
       {"B_Finger3_Left", "B_Finger3_Right", "B_Toe_Left", "B_Toe_Right", "B_EyeBrow_Left"},
       // 21 of 54: B_Root_Pelvis_T, B_Root_Neck_T and B_Root_Neck_H sit on their parents.
       {"B_Root_Pelvis_L", "B_LowerPelvis",    "B_Hip_Left",
        "B_Knee_Left",     "B_Ankle_Left",     "B_Hip_Right",
        "B_Knee_Right",    "B_Ankle_Right",    "B_Spine1",
        "B_Spine2",        "B_Spine3",         "B_Spine4",
        "B_Clavicle_Left", "B_UpperArm_Left",  "B_ForeArm_Left",
        "B_Hand_Left",     "B_Clavicle_Right", "B_UpperArm_Right",
        "B_ForeArm_Right", "B_Hand_Right",     "B_Neck"},
       "a man, 54 bones with fingers, face and ponytail"},
      {"FBX/animation_with_skeleton.fbx",
       Reference{},
       // A bar bent by two chains of seven bones: its ends are the first bone and the second
       // chain's tail.
       {"Bone", "Bone.013_end"},
       {"Bone", "Bone.001", "Bone.002", "Bone.003", "Bone.004", "Bone.005", "Bone.006", "Bone.007",
        "Bone.008", "Bone.009", "Bone.010", "Bone.011", "Bone.012", "Bone.013"},
       "a bar on 14 bones (Blender), no character"},
      {"Collada/human.zae", std::nullopt, {}, {}, "MakeHuman base mesh and eyes, no bones"},
      {"SMD/WusonSMD.smd", Reference{"X/Testwuson.X", kSwapYZ}, wuson_tips, wuson_major,
       "its own one bone stands at the origin; the artist's 38 from Testwuson.X"},
      {"MS3D/Wuson.ms3d", Reference{"X/Testwuson.X", kNegateZ}, wuson_tips, wuson_major,
       "no bones of its own; the artist's 38 from Testwuson.X"},
      {"FBX/spider.fbx", std::nullopt, {}, {}, "one node per body part, no bones"},
  };
}

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Corners at the very same position merged: what a triangle soup needs before a pipeline
// that caps boundary loops sees it. Only for the second table, which asks what the rig would
// be if the pipeline did this itself.
RawMesh weld_identical_positions(const RawMesh& mesh) {
  RawMesh welded;
  std::map<std::tuple<float, float, float>, int> index_of;
  std::vector<int> remap(mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3& p = mesh.positions[i];
    const auto [it, fresh] =
        index_of.emplace(std::make_tuple(p.x, p.y, p.z), int(welded.positions.size()));
    if (fresh) welded.positions.push_back(p);
    remap[i] = it->second;
  }
  for (const auto& t : mesh.triangles)
    welded.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
  return welded;
}

// Mapped reference surface against the model's, vertex to nearest vertex both ways, as a
// fraction of the diagonal; small means the same surface.
double surface_mismatch(const RawMesh& model, const RawMesh& reference, const glm::dmat3& map,
                        double diagonal) {
  auto one_way = [](const std::vector<glm::dvec3>& from, const std::vector<glm::dvec3>& to) {
    double worst = 0.0;
    for (std::size_t i = 0; i < from.size(); i += 7) {  // every 7th vertex: thousands suffice
      double nearest = INFINITY;
      for (const glm::dvec3& q : to) nearest = std::min(nearest, glm::distance(from[i], q));
      worst = std::max(worst, nearest);
    }
    return worst;
  };
  std::vector<glm::dvec3> a, b;
  for (const glm::vec3& p : model.positions) a.push_back(glm::dvec3(p));
  for (const glm::vec3& p : reference.positions) b.push_back(map * glm::dvec3(p));
  return std::max(one_way(a, b), one_way(b, a)) / diagonal;
}

struct Artist {
  FileSkeleton skeleton;  // in the model's coordinates
  std::string source;     // the file it came from
};

std::vector<glm::dvec3> positions_named(const Artist& artist, const std::vector<std::string>& names,
                                        const std::string& model) {
  std::vector<glm::dvec3> positions;
  for (const std::string& name : names) {
    const auto& all = artist.skeleton.names;
    const auto found = std::find(all.begin(), all.end(), name);
    if (found == all.end())
      throw std::runtime_error(model + ": the artist skeleton has no joint '" + name + "'");
    positions.push_back(artist.skeleton.positions[std::size_t(found - all.begin())]);
  }
  return positions;
}

double inside_share(const RawMesh& mesh, const std::vector<glm::dvec3>& points) {
  if (points.empty()) return 0.0;
  const auto inside = std::count_if(points.begin(), points.end(),
                                    [&](const glm::dvec3& p) { return is_inside(mesh, p); });
  return double(inside) / double(points.size());
}

std::string percent(double fraction) {
  if (!std::isfinite(fraction)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.1f%%", 100.0 * fraction);
  return text;
}

std::string mark(bool met) {
  return met ? "yes" : "**no**";
}

std::string milliseconds(double ms) {
  if (!std::isfinite(ms)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.0f", ms);
  return text;
}

// One rig compared with the artist's; the table row as cells.
struct Comparison {
  bool rigged = false;
  std::string failure;
  int joints = 0, roots = 0, end_joints = 0;
  double cd_major = NAN, cd_all = NAN, recall = NAN, inside = NAN, rig_ms = 0.0;
  std::vector<std::string> missed_tips;  // no end joint of ours within the radius
  Skeleton skeleton;
  SkinWeights weights;
};

Comparison compare(const RawMesh& mesh, const std::optional<Artist>& artist, const ModelCase& c,
                   double diagonal) {
  Comparison result;
  const Clock::time_point start = Clock::now();
  RigResult rig;
  try {
    rig = RigJob{&mesh, RigParams{}}.Run();
  } catch (const RigError& error) {
    result.failure = error.what();
    return result;
  }
  result.rig_ms = ms_since(start);
  result.rigged = true;
  result.skeleton = rig.skeleton;
  result.weights = rig.weights;
  const std::vector<glm::dvec3> ours = joint_positions(rig.skeleton);
  result.joints = int(ours.size());
  result.roots = count_roots(rig.skeleton);
  const std::vector<glm::dvec3> ends = end_joint_positions(rig.skeleton);
  result.end_joints = int(ends.size());
  result.inside = inside_share(mesh, ours);
  if (artist) {
    result.cd_major =
        chamfer_joint_distance(ours, positions_named(*artist, c.major, c.model), diagonal);
    result.cd_all = chamfer_joint_distance(ours, artist->skeleton.positions, diagonal);
    const std::vector<glm::dvec3> tips = positions_named(*artist, c.tips, c.model);
    result.recall = limb_tip_recall(tips, ends, kTipRadius * diagonal);
    for (std::size_t t = 0; t < tips.size(); ++t)
      if (limb_tip_recall({tips[t]}, ends, kTipRadius * diagonal) == 0.0)
        result.missed_tips.push_back(c.tips[t]);
  }
  return result;
}

std::string row(const ModelCase& c, const RawMesh& mesh, const std::optional<Artist>& artist,
                const Comparison& r) {
  auto cells = [](const std::vector<std::string>& values) {
    std::string line = "|";
    for (const std::string& value : values) line += " " + value + " |";
    return line + "\n";
  };
  const std::string name = std::filesystem::path(c.model).filename().string();
  const std::string artist_joints =
      artist ? std::to_string(c.major.size()) + " (" + std::to_string(artist->skeleton.size()) + ")"
             : "-";
  const std::string vertices = std::to_string(mesh.positions.size());
  if (!r.rigged)
    return cells({name, vertices, artist_joints, "rig failed: " + r.failure, "", "", "", "", "", "",
                  "", "", ""});
  const std::string ours = std::to_string(r.joints), roots = std::to_string(r.roots),
                    ends = std::to_string(r.end_joints);
  if (!artist)
    return cells(
        {name, vertices, "-", ours, "-", roots, ends, "-", "-", "-", "-", percent(r.inside), "-"});
  const double ratio = double(r.joints) / double(c.major.size());
  const bool cd_met = r.cd_major <= kCdJ2JTarget;
  const bool recall_met = r.recall >= kTipRecallTarget;
  const bool count_met = ratio >= kJointRatioLow && ratio <= kJointRatioHigh;
  char ratio_text[32];
  std::snprintf(ratio_text, sizeof ratio_text, "%.2fx", ratio);
  std::string missed;
  for (const std::string& tip : r.missed_tips) missed += (missed.empty() ? "" : ", ") + tip;
  return cells({name, vertices, artist_joints, ours, ratio_text + (" " + mark(count_met)), roots,
                ends, percent(r.cd_major) + " " + mark(cd_met), percent(r.cd_all),
                percent(r.recall) + " " + mark(recall_met), missed.empty() ? "-" : missed,
                percent(r.inside), (cd_met && recall_met && count_met) ? "all three" : "not all"});
}

const char* kHeader =
    "| model | vertices | artist major (all) joints | our joints | ours / major (0.5-1.5x) | "
    "our roots | our end joints | CD-J2J major (<= 4%) | CD-J2J all | tip recall (>= 90%) | "
    "tips missed | our joints inside | targets |\n"
    "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---|\n";

LineGraph graph_of(const FileSkeleton& skeleton) {
  LineGraph graph;
  graph.points = skeleton.positions;
  for (std::size_t j = 0; j < skeleton.size(); ++j)
    if (skeleton.parents[j] >= 0) graph.edges.push_back({skeleton.parents[j], int(j)});
  return graph;
}

int tile(const std::filesystem::path& out, const std::filesystem::path& left,
         const std::filesystem::path& right) {
  const Image a = read_image(left), b = read_image(right);
  if (a.height != b.height) {
    std::fprintf(stderr, "bench_artist --tile: %s and %s differ in height\n", left.string().c_str(),
                 right.string().c_str());
    return 1;
  }
  constexpr int kGap = 8;  // a white seam so the two pictures read as two
  Image joined;
  joined.width = a.width + kGap + b.width;
  joined.height = a.height;
  joined.rgba.assign(std::size_t(joined.width) * std::size_t(joined.height) * 4, 255);
  for (int y = 0; y < joined.height; ++y) {
    std::copy_n(&a.rgba[std::size_t(y) * a.width * 4], std::size_t(a.width) * 4,
                &joined.rgba[std::size_t(y) * joined.width * 4]);
    std::copy_n(&b.rgba[std::size_t(y) * b.width * 4], std::size_t(b.width) * 4,
                &joined.rgba[(std::size_t(y) * joined.width + a.width + kGap) * 4]);
  }
  write_png(out, joined);
  return 0;
}

int run(int argc, char** argv) {
  std::filesystem::path models = "/usr/share/assimp/models";
  std::optional<std::filesystem::path> out;
  if (argc == 5 && std::string(argv[1]) == "--tile") return tile(argv[2], argv[3], argv[4]);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--models" && i + 1 < argc) {
      models = argv[++i];
    } else if (arg == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: bench_artist [--models DIR] [--out DIR]\n"
                   "       bench_artist --tile OUT.png LEFT.png RIGHT.png\n");
      return 1;
    }
  }
  if (out) std::filesystem::create_directories(*out);

  std::string imported_table = kHeader, welded_table = kHeader, sources;
  for (const ModelCase& c : model_cases()) {
    MeshWarnings warnings;
    const Clock::time_point read_start = Clock::now();
    const ImportedScene scene = read_scene(models / c.model, warnings);
    const double read_ms = ms_since(read_start);
    const RawMesh& mesh = scene.mesh;
    const double diagonal = compute_bounding_box(mesh.positions).diagonal();

    std::optional<Artist> artist;
    if (c.reference) {
      Artist found;
      if (c.reference->file == nullptr) {
        found.skeleton = scene.skeleton;
        found.source = c.model;
      } else {
        MeshWarnings ignored;
        const ImportedScene other = read_scene(models / c.reference->file, ignored);
        const double mismatch = surface_mismatch(mesh, other.mesh, c.reference->to_model, diagonal);
        if (mismatch > 1e-4)
          throw std::runtime_error(std::string(c.model) + ": " + c.reference->file +
                                   " mapped is not the same surface (off by " + percent(mismatch) +
                                   " of the diagonal)");
        found.skeleton = other.skeleton;
        for (glm::dvec3& p : found.skeleton.positions) p = c.reference->to_model * p;
        found.source = c.reference->file;
      }
      artist = std::move(found);
    }

    const Comparison imported = compare(mesh, artist, c, diagonal);
    const RawMesh welded_mesh = weld_identical_positions(mesh);
    const Comparison welded = compare(welded_mesh, artist, c, diagonal);
    imported_table += row(c, mesh, artist, imported);
    welded_table += row(c, welded_mesh, artist, welded);

    const std::string name = std::filesystem::path(c.model).filename().string();
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %zu | %s | %.1f | %s | %s | %s |\n", name.c_str(),
                  mesh.triangles.size(), artist ? artist->source.c_str() : "-", read_ms,
                  milliseconds(imported.rigged ? imported.rig_ms : NAN).c_str(),
                  milliseconds(welded.rigged ? welded.rig_ms : NAN).c_str(), c.note);
    sources += line;

    if (out) {
      const std::string stem = std::filesystem::path(c.model).stem().string();
      if (artist)
        write_line_graph(*out / (stem + ".artist.obj"), graph_of(artist->skeleton),
                         "The artist's skeleton of " + std::string(c.model) + ", from " +
                             artist->source + ", in the model's coordinates");
      if (imported.rigged) {
        write_skeleton(*out / (stem + ".skel"), imported.skeleton);
        write_skin_weights(*out / (stem + ".weights"), imported.weights, imported.skeleton);
      }
    }
  }

  std::printf("### As imported\n\n%s\n", imported_table.c_str());
  std::printf(
      "### With the corners at one position merged first\n\n"
      "The importer keeps every vertex the file has; several of these loaders give each "
      "triangle corner its own, so the surface arrives as a triangle soup. Here the same "
      "meshes with identical positions merged before `RigJob`, the clean-up the pipeline is "
      "to do itself:\n\n%s\n",
      welded_table.c_str());
  std::printf(
      "### Sources and times\n\n"
      "| model | triangles | artist skeleton from | read ms | rig ms (as imported) | rig ms "
      "(merged) | note |\n|---|---:|---|---:|---:|---:|---|\n%s",
      sources.c_str());
  return 0;
}

}  // namespace
}  // namespace a3d

int main(int argc, char** argv) {
  try {
    return a3d::run(argc, argv);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_artist: %s\n", error.what());
    return 2;
  }
}
