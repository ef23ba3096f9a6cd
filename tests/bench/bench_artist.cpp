// Our rigs against the artists' (docs/benchmarks.md, "Against the artist's skeleton"): the
// rigged characters of Debian's assimp-testmodels, imported at their rest pose, rigged by
// RigJob at its defaults, and compared with the skeleton the artist built into the file.
//
//   bench_artist [--models DIR] [--out DIR] [--fingers auto|off] > artist.md
//       DIR: assimp-testmodels' models folder (default /usr/share/assimp/models)
//       --out: per model <name>.artist.obj (the artist's skeleton as OBJ lines, in the
//              model's coordinates), <name>.skel and <name>.weights (ours), for
//              tests/bench/make_artist_pictures.sh
//       --distances: per model, each joint of ours and of the artist's with the other's
//              nearest joint and their distance (the two halves of CD-J2J all)
//   bench_artist --tile OUT.png LEFT.png RIGHT.png
//       the two pictures side by side, for make_artist_pictures.sh
//
// Figures (Markdown tables on stdout):
//   CD-J2J     RigNet's chamfer joint distance (skeleton_metrics.h) over the mesh's bounding-box
//              diagonal, against the artist's major joints (and against all of them)
//   tip recall the artist's limb tips with one of our end joints within 10% of the diagonal
//   joints     ours (our finger chains aside) against the artist's major joints: fingers, toes,
//              face, eye, jaw, hair, twist, helper and end bones aside
//   fingers    the artist's finger bones (named finger or thumb), ours, the artist's fingertips
//              with one of ours within 2% of the diagonal, and CD-J2J between the two sets
//   inside     our joints inside the surface (exact winding number, engine/mesh_queries.h)
// Targets (the issue's): CD-J2J <= 4%, tip recall >= 90%, joints 0.5-1.5x the major joints.
#include "engine/line_graph.h"
#include "engine/media/image.h"
#include "engine/mesh_queries.h"
#include "engine/scene_import.h"
#include "engine/stopwatch.h"
#include "skeleton/rig.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/skeleton_metrics.h"
#include "skeleton/weights_io.h"
#include "tests/artist_models.h"
#include "tests/bench/bench_support.h"

#include <glm/mat3x3.hpp>

#include <algorithm>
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

using test::Artist;
using test::ModelCase;

constexpr double kCdJ2JTarget = 0.04;
constexpr double kTipRecallTarget = 0.90;
constexpr double kTipRadius = 0.10;  // of the diagonal
constexpr double kJointRatioLow = 0.5, kJointRatioHigh = 1.5;
constexpr double kFingertipRadius = 0.02;   // of the diagonal: a fingertip, not the hand
FingerMode g_fingers = kDefaultFingerMode;  // --fingers
bool g_distances = false;                   // --distances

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

// Every joint of each skeleton with the nearest joint of the other and the distance over the
// diagonal, farthest first: the two halves of CD-J2J "all", so the joints that cost most show.
std::string nearest_joints(const std::string& model, const Skeleton& ours, const Artist& artist,
                           double diagonal) {
  struct Pair {
    double distance;
    std::string from, to;
  };
  auto nearest = [&](const glm::dvec3& p, const auto& positions, const auto& name_of) {
    Pair best{INFINITY, "", ""};
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const double d = glm::distance(p, positions[i]) / diagonal;
      if (d < best.distance) best = {d, "", name_of(i)};
    }
    return best;
  };
  const std::vector<glm::dvec3> our_positions = joint_positions(ours);
  std::vector<Pair> from_ours, from_artist;
  for (std::size_t j = 0; j < ours.joints.size(); ++j) {
    Pair pair = nearest(ours.joints[j].position, artist.skeleton.positions,
                        [&](std::size_t i) { return artist.skeleton.names[i]; });
    pair.from = ours.joints[j].name;
    from_ours.push_back(pair);
  }
  for (std::size_t b = 0; b < artist.skeleton.size(); ++b) {
    Pair pair = nearest(artist.skeleton.positions[b], our_positions,
                        [&](std::size_t i) { return ours.joints[i].name; });
    pair.from = artist.skeleton.names[b];
    from_artist.push_back(pair);
  }
  std::string text;
  auto table = [&](const char* title, std::vector<Pair> pairs) {
    std::stable_sort(pairs.begin(), pairs.end(),
                     [](const Pair& a, const Pair& b) { return a.distance > b.distance; });
    double sum = 0.0;
    for (const Pair& pair : pairs) sum += pair.distance;
    text += "\n#### " + model + ": " + title + " (mean " +
            percent(pairs.empty() ? NAN : sum / double(pairs.size())) +
            ")\n\n| joint | nearest | distance |\n|---|---|---:|\n";
    for (const Pair& pair : pairs)
      text += "| " + pair.from + " | " + pair.to + " | " + percent(pair.distance) + " |\n";
  };
  table("ours to the artist's nearest", from_ours);
  table("the artist's to our nearest", from_artist);
  return text;
}

// One rig compared with the artist's; the table row as cells.
struct Comparison {
  bool rigged = false;
  std::string failure;
  int joints = 0, roots = 0, end_joints = 0;
  double cd_major = NAN, cd_all = NAN, recall = NAN, inside = NAN, rig_ms = 0.0;
  // Fingers: the artist's finger bones (named finger or thumb) and their chains' ends, our
  // finger chains, the share of the artist's fingertips with one of our fingertips within
  // kFingertipRadius, and CD-J2J between the two sets of finger joints.
  int artist_finger_joints = 0, artist_fingertips = 0, our_fingers = 0;
  double fingertip_recall = NAN, cd_fingers = NAN;
  std::vector<std::string> missed_tips;  // no end joint of ours within the radius
  std::string distances;                 // --distances: nearest_joints' tables
  Skeleton skeleton;
  SkinWeights weights;
};

Comparison compare(const RawMesh& mesh, const std::optional<Artist>& artist, const ModelCase& c,
                   double diagonal) {
  Comparison result;
  const Stopwatch start;
  RigResult rig;
  try {
    RigParams params;
    params.fingers = g_fingers;
    rig = RigJob{&mesh, params}.Run();
  } catch (const RigError& error) {
    result.failure = error.what();
    return result;
  }
  result.rig_ms = start.elapsed_ms();
  result.rigged = true;
  result.skeleton = rig.skeleton;
  result.weights = rig.weights;
  const std::vector<glm::dvec3> ours = joint_positions(rig.skeleton);
  result.joints = int(ours.size());
  result.roots = count_roots(rig.skeleton);
  const std::vector<glm::dvec3> ends = end_joint_positions(rig.skeleton);
  result.end_joints = int(ends.size());
  result.inside = inside_share(mesh, ours);
  result.our_fingers = rig.fingers.fingers;
  std::vector<glm::dvec3> body_joints, our_finger_joints, our_fingertips;
  std::vector<int> children(rig.skeleton.joints.size(), 0);
  for (const Joint& joint : rig.skeleton.joints)
    if (joint.parent >= 0) ++children[std::size_t(joint.parent)];
  for (std::size_t j = 0; j < rig.skeleton.joints.size(); ++j) {
    const Joint& joint = rig.skeleton.joints[j];
    if (joint.name.rfind("finger", 0) != 0) {
      body_joints.push_back(joint.position);
      continue;
    }
    our_finger_joints.push_back(joint.position);
    if (children[j] == 0) our_fingertips.push_back(joint.position);
  }
  if (artist) {
    const FileSkeleton& bones = artist->skeleton;
    std::vector<int> artist_children(bones.size(), 0);
    for (std::size_t b = 0; b < bones.size(); ++b)
      if (bones.parents[b] >= 0) ++artist_children[std::size_t(bones.parents[b])];
    std::vector<glm::dvec3> artist_fingers, artist_tips;
    for (std::size_t b = 0; b < bones.size(); ++b) {
      std::string name = bones.names[b];
      std::transform(name.begin(), name.end(), name.begin(),
                     [](unsigned char ch) { return char(std::tolower(ch)); });
      if (name.find("finger") == std::string::npos && name.find("thumb") == std::string::npos)
        continue;
      artist_fingers.push_back(bones.positions[b]);
      if (artist_children[b] == 0) artist_tips.push_back(bones.positions[b]);
    }
    result.artist_finger_joints = int(artist_fingers.size());
    result.artist_fingertips = int(artist_tips.size());
    if (!artist_tips.empty())
      result.fingertip_recall =
          limb_tip_recall(artist_tips, our_fingertips, kFingertipRadius * diagonal);
    if (!artist_fingers.empty() && !our_finger_joints.empty())
      result.cd_fingers = chamfer_joint_distance(our_finger_joints, artist_fingers, diagonal);
    // The major joints leave the artist's fingers out; ours too.
    result.cd_major = chamfer_joint_distance(
        body_joints, test::positions_named(*artist, c.major, c.model), diagonal);
    result.cd_all = chamfer_joint_distance(ours, artist->skeleton.positions, diagonal);
    if (g_distances)
      result.distances = nearest_joints(std::filesystem::path(c.model).filename().string(),
                                        rig.skeleton, *artist, diagonal);
    const std::vector<glm::dvec3> tips = test::positions_named(*artist, c.tips, c.model);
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
  // The major joints leave the artist's fingers out; the ratio leaves ours out too.
  const double ratio = double(r.joints - 4 * r.our_fingers) / double(c.major.size());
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
    } else if (arg == "--distances") {
      g_distances = true;
    } else if (arg == "--fingers" && i + 1 < argc && parse_finger_mode(argv[i + 1])) {
      g_fingers = *parse_finger_mode(argv[++i]);
    } else {
      std::fprintf(
          stderr,
          "usage: bench_artist [--models DIR] [--out DIR] [--fingers auto|off] [--distances]\n"
          "       bench_artist --tile OUT.png LEFT.png RIGHT.png\n");
      return 1;
    }
  }
  if (out) std::filesystem::create_directories(*out);

  std::string imported_table = kHeader, welded_table = kHeader, sources, fingers, distances;
  for (const ModelCase& c : test::model_cases()) {
    MeshWarnings warnings;
    const Stopwatch read_start;
    const ImportedScene scene = read_scene(models / c.model, warnings);
    const double read_ms = read_start.elapsed_ms();
    const RawMesh& mesh = scene.mesh;
    const double diagonal = compute_bounding_box(mesh.positions).diagonal();

    const std::optional<Artist> artist = test::load_artist(models, c, scene);

    const Comparison imported = compare(mesh, artist, c, diagonal);
    const RawMesh welded_mesh = weld_identical_positions(mesh);
    const Comparison welded = compare(welded_mesh, artist, c, diagonal);
    imported_table += row(c, mesh, artist, imported);
    distances += imported.distances;
    welded_table += row(c, welded_mesh, artist, welded);

    const std::string name = std::filesystem::path(c.model).filename().string();
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %zu | %s | %.1f | %s | %s | %s |\n", name.c_str(),
                  mesh.triangles.size(), artist ? artist->source.c_str() : "-", read_ms,
                  milliseconds(imported.rigged ? imported.rig_ms : NAN).c_str(),
                  milliseconds(welded.rigged ? welded.rig_ms : NAN).c_str(), c.note);
    sources += line;
    if (imported.rigged)
      fingers += "| " + name + " | " + std::to_string(imported.artist_finger_joints) + " (" +
                 std::to_string(imported.artist_fingertips) + ") | " +
                 std::to_string(imported.our_fingers) + " | " + percent(imported.fingertip_recall) +
                 " | " + percent(imported.cd_fingers) + " | " + percent(imported.cd_all) + " |\n";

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
  std::printf(
      "\n### Fingers (as imported, --fingers %s)\n\n"
      "| model | artist finger joints (tips) | our finger chains | fingertip recall (within 2%% "
      "of the diagonal) | CD-J2J fingers | CD-J2J all |\n|---|---:|---:|---:|---:|---:|\n%s",
      finger_mode_name(g_fingers), fingers.c_str());
  if (g_distances) std::printf("\n### Nearest joints (as imported)\n%s", distances.c_str());
  return 0;
}

}  // namespace
}  // namespace a3d

int main(int argc, char** argv) {
  return a3d::bench::guarded_main("bench_artist", 2, a3d::run, argc, argv);
}
