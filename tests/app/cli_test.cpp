#include "app/cli/cli.h"

#include "animation/bvh.h"
#include "animation/clip.h"
#include "animation/clip_io.h"
#include "animation/pose.h"
#include "app/document/project.h"
#include "engine/file_io.h"
#include "engine/line_graph.h"
#include "engine/mesh_io.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/skin_weights.h"

#include "tests/app/cli_run.h"
#include "tests/clip_travel.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <cstdint>
#include <cstring>
#include <glm/geometric.hpp>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <tuple>

namespace a3d {
namespace {

using test::run;
using test::Run;

}  // namespace

TEST_CASE("info --json gives the elephant's counts under the documented keys") {
  const Run result = run({"info", test::test_mesh("elephant.off").string(), "--json"});
  REQUIRE(result.exit_code() == kExitOk);
  const auto doc = nlohmann::json::parse(result.out);
  CHECK(doc.at("vertices") == 2775);
  CHECK(doc.at("faces") == 5558);
  CHECK(doc.at("components") == 1);
  CHECK(doc.at("boundary_loops") == 0);
  CHECK(doc.at("non_manifold_edges") == 0);
  CHECK(doc.at("degenerate_faces") == 0);
  for (int axis = 0; axis < 3; ++axis) {
    CHECK(doc.at("bbox_min").at(axis).get<double>() < doc.at("bbox_max").at(axis).get<double>());
  }
}

// A figure on a display base, with a loose card beside it, split per face as some exporters
// write: three parts after clean-up, numbered by their first face.
std::filesystem::path figure_on_a_base(const test::ScratchDir& dir) {
  std::string obj;
  auto box = [&obj](float x0, float y0, float z0, float x1, float y1, float z1) {
    // Every face with vertices of its own.
    const float c[8][3] = {{x0, y0, z0}, {x1, y0, z0}, {x0, y1, z0}, {x1, y1, z0},
                           {x0, y0, z1}, {x1, y0, z1}, {x0, y1, z1}, {x1, y1, z1}};
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
      for (int corner : {q[0], q[1], q[2], q[0], q[2], q[3]})
        obj += "v " + std::to_string(c[corner][0]) + " " + std::to_string(c[corner][1]) + " " +
               std::to_string(c[corner][2]) + "\n";
      obj += "f -6 -5 -4\nf -3 -2 -1\n";
    }
  };
  box(-0.2f, 0.0f, -0.2f, 0.2f, 2.0f, 0.2f);               // a standing figure
  box(-1.5f, -0.1f, -1.5f, 1.5f, 0.0f, 1.5f);              // the base it stands on, much heavier
  obj += "v 3 0 0\nv 3.5 0 0\nv 3.5 0.5 0\nf -3 -2 -1\n";  // a card
  const std::filesystem::path file = dir / "figure.obj";
  test::write_text(file, obj);
  return file;
}

TEST_CASE("info --json lists the clean-up and the parts with their roles") {
  test::ScratchDir dir;
  const Run result = run({"info", figure_on_a_base(dir).string(), "--json"});
  REQUIRE(result.exit_code() == kExitOk);
  const auto doc = nlohmann::json::parse(result.out);
  CHECK(doc.at("vertices") == 36 * 2 + 3);
  CHECK(doc.at("cleanup").at("vertices_merged") == 2 * (36 - 8));
  const auto& parts = doc.at("parts");
  REQUIRE(parts.size() == 3);
  CHECK(parts.at(0).at("role") == "body");
  CHECK(parts.at(1).at("role") == "prop");  // the base, though it is the heaviest
  CHECK(parts.at(1).at("shape") == "plate");
  CHECK(parts.at(2).at("role") == "accessory");
  CHECK(parts.at(2).at("shape") == "card");
  for (const auto& part : parts) {
    CHECK(part.at("faces").get<int>() > 0);
    CHECK_FALSE(part.at("reason").get<std::string>().empty());
  }
}

TEST_CASE("rig --body makes the named parts the body; a part the model lacks is a usage error") {
  test::ScratchDir dir;
  const std::filesystem::path file = figure_on_a_base(dir);
  Run result = run({"rig", file.string(), "--out", (dir / "out").string(), "--json"});
  REQUIRE(result.exit_code() == kExitOk);
  auto doc = nlohmann::json::parse(result.out);
  CHECK(doc.at("counts").at("roots") == 1);
  CHECK(doc.at("params").at("body") == nlohmann::json::array({0}));
  // The base follows one of the figure's joints rigidly; the card takes the weights of the skin
  // under it, and is named for the joint that carries most of them.
  CHECK(doc.at("parts").at(1).at("bone").is_string());
  CHECK(doc.at("parts").at(2).at("bone").is_string());
  CHECK(doc.at("weights").at("transferred_vertices").get<int>() > 0);
  // The base is the one prop, held by that joint; the figure stands on it, cutting into nothing.
  REQUIRE(doc.at("props").size() == 1);
  CHECK(doc.at("props").at(0).at("part") == 1);
  CHECK(doc.at("props").at(0).at("joint") == doc.at("parts").at(1).at("bone"));
  CHECK(doc.at("props").at(0).at("collides_with").empty());

  result = run({"rig", file.string(), "--out", (dir / "out").string(), "--json", "--body", "1"});
  REQUIRE(result.exit_code() == kExitOk);
  doc = nlohmann::json::parse(result.out);
  CHECK(doc.at("parts").at(0).at("role") != "body");
  CHECK(doc.at("parts").at(1).at("role") == "body");
  for (const auto& joint : doc.at("joints"))
    CHECK(joint.at("position").at(1).get<double>() < 0.01);  // in the base now

  result = run({"rig", file.string(), "--out", (dir / "out").string(), "--body", "0,7"});
  CHECK(result.exit_code() == kExitUsage);
  CHECK(result.err.find("no part 7") != std::string::npos);
  result = run({"rig", file.string(), "--out", (dir / "out").string(), "--body", "zero"});
  CHECK(result.exit_code() == kExitUsage);
}

TEST_CASE("info --json counts the holes of elephant-with-holes") {
  const Run result = run({"info", "--json", test::test_mesh("elephant-with-holes.off").string()});
  REQUIRE(result.exit_code() == kExitOk);
  const auto doc = nlohmann::json::parse(result.out);
  CHECK(doc.at("vertices") == 2798);
  CHECK(doc.at("faces") == 4463);
  CHECK(doc.at("boundary_loops").get<int>() > 0);
}

TEST_CASE("info as text names every figure") {
  const Run result = run({"info", test::test_mesh("man.off").string()});
  REQUIRE(result.exit_code() == kExitOk);
  CHECK(result.out.find("17495") != std::string::npos);
  CHECK(result.out.find("34986") != std::string::npos);
  CHECK(result.out.find("boundary loops") != std::string::npos);
}

TEST_CASE("info on an unreadable file exits 2 and names the file and line on stderr") {
  const Run bad = run({"info", (test::test_data_dir() / "badinput" / "invalid.off").string()});
  CHECK(bad.exit_code() == kExitBadInput);
  CHECK(bad.err.find("invalid.off:6:") != std::string::npos);
  CHECK(bad.out.empty());

  const Run missing = run({"info", "/nonexistent/nothing.off"});
  CHECK(missing.exit_code() == kExitBadInput);
  CHECK(missing.err.find("nothing.off") != std::string::npos);
}

TEST_CASE("info --json adds the file's own skeleton for a rigged scene file") {
  const Run result = run({"info", "--json", test::assimp_model("X/BCN_Epileptic.X").string()});
  REQUIRE(result.exit_code() == kExitOk);
  const auto doc = nlohmann::json::parse(result.out);
  CHECK(doc.at("vertices") == 15378);
  CHECK(doc.at("faces") == 5126);
  const auto& joints = doc.at("file_skeleton").at("joints");
  REQUIRE(joints.size() == 54);
  CHECK(joints[0].at("name") == "B_Root_Pelvis_L");
  CHECK(joints[0].at("parent") == -1);
  for (std::size_t j = 1; j < joints.size(); ++j) {
    CHECK(joints[j].at("parent").get<int>() >= 0);
    CHECK(joints[j].at("parent").get<int>() < int(j));
    CHECK(joints[j].at("position").size() == 3);
  }
  // Text: one line for it.
  const Run text = run({"info", test::assimp_model("X/BCN_Epileptic.X").string()});
  CHECK(text.out.find("file skeleton           54 joints, root B_Root_Pelvis_L") !=
        std::string::npos);
  // Files without bones, and OFF files, have no such key.
  for (const std::string& file : {test::assimp_model("Collada/human.zae").string(),
                                  test::test_mesh("elephant.off").string()}) {
    const Run other = run({"info", "--json", file});
    REQUIRE(other.exit_code() == kExitOk);
    CHECK_FALSE(nlohmann::json::parse(other.out).contains("file_skeleton"));
  }
}

TEST_CASE("info, rig and pose on a damaged scene file exit 2 and name the file") {
  test::ScratchDir dir;
  test::write_text(dir / "empty.fbx", "");
  const std::string glb =
      read_file(test::assimp_model("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"));
  test::write_text(dir / "truncated.glb", glb.substr(0, glb.size() / 2));
  for (const char* name : {"empty.fbx", "truncated.glb"}) {
    CAPTURE(name);
    const std::string file = (dir / name).string();
    const Run info = run({"info", file});
    CHECK(info.exit_code() == kExitBadInput);
    CHECK(info.err.find(file + ": ") != std::string::npos);
    CHECK(info.out.empty());
    const Run rig = run({"rig", file, "--out", dir.path().string()});
    CHECK(rig.exit_code() == kExitBadInput);
    CHECK(rig.err.find(file + ": ") != std::string::npos);
  }
}

TEST_CASE("a glb with one byte of its buffer changed: info says no face is left, rig exits 2") {
  // One byte of a position's float (its exponent) makes that coordinate about 1e37, and every
  // other face degenerate beside the model's size; info and rig died with SIGSEGV in
  // assign_part_roles. The repository's cube (made for this: its vertex 1's x, 0x3f -> 0x7e),
  // and assimp's BoxTextured.glb damaged the same way here.
  test::ScratchDir dir;
  std::string box = read_file(test::assimp_model("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"));
  std::uint32_t json_length;
  std::memcpy(&json_length, box.data() + 12, 4);
  const nlohmann::json gltf = nlohmann::json::parse(box.substr(20, json_length));
  const nlohmann::json& position =
      gltf["accessors"][gltf["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>()];
  const nlohmann::json& view = gltf["bufferViews"][position["bufferView"].get<int>()];
  const std::size_t first_x = 20 + json_length + 8 + view.value("byteOffset", std::size_t(0)) +
                              position.value("byteOffset", std::size_t(0));
  box[first_x + 3] = char(0x7e);
  test::write_text(dir / "BoxTextured-one-byte-changed.glb", box);
  for (const std::filesystem::path& file :
       {test::source_dir() / "tests/fuzz/regressions/cube-one-byte-changed.glb",
        dir / "BoxTextured-one-byte-changed.glb"}) {
    CAPTURE(file);
    const Run info = run({"info", file.string()});
    CHECK(info.exit_code() == kExitOk);
    CHECK(info.out.find("no face left after the clean-up: nothing to rig") != std::string::npos);
    const Run json = run({"info", file.string(), "--json"});
    REQUIRE(json.exit_code() == kExitOk);
    const nlohmann::json doc = nlohmann::json::parse(json.out);
    CHECK(doc["faces"].get<int>() == 12);
    CHECK(doc["cleanup"]["degenerate_faces_removed"].get<int>() == 12);
    CHECK(doc["parts"].empty());
    const Run rig = run({"rig", file.string(), "--out", dir.path().string()});
    CHECK(rig.exit_code() == kExitBadInput);
    CHECK(rig.err.find(file.string() + ": no face is left after the clean-up (12 of 12 faces") !=
          std::string::npos);
  }
}

TEST_CASE("a malformed command line is a usage error with a hint") {
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"frobnicate"},
                                             {"info"},
                                             {"info", "a.off", "--bogus"},
                                             {"open"},
                                             {"open", "a.off", "--size", "12x"},
                                             {"open", "a.off", "--frames", "-3"},
                                             {"open", "a.off", "b.off"},
                                             {"open", "a.off", "--screenshot"},
                                             {"open", "a.off", "--select"},
                                             {"open", "a.off", "--select", "knee_l"},
                                             {"open", "a.off", "--overlay", "heat"}}) {
    CAPTURE(args.front());
    const Run result = run(args);
    CHECK(result.exit_code() == kExitUsage);
    CHECK(result.err.find("animate3d --help") != std::string::npos);
  }
}

TEST_CASE("--help lists every command and --version prints the version") {
  const Run help = run({"--help"});
  CHECK(help.exit_code() == kExitOk);
  for (const char* word : {"open", "info", "--screenshot", "--frames", "--size", "--json"}) {
    CHECK(help.out.find(word) != std::string::npos);
  }
  const Run version = run({"--version"});
  CHECK(version.exit_code() == kExitOk);
  CHECK(version.out.rfind("animate3d ", 0) == 0);
}

TEST_CASE("open asks for the window with the file, screenshot, frames and size given") {
  const Run result =
      run({"open", "model.obj", "--screenshot", "out.png", "--frames", "7", "--size", "640x480"});
  const auto& request = std::get<GuiRequest>(result.outcome);
  CHECK(request.file == std::filesystem::path("model.obj"));
  CHECK(request.screenshot == std::filesystem::path("out.png"));
  CHECK(request.frames == 7);
  CHECK(request.width == 640);
  CHECK(request.height == 480);
}

TEST_CASE("no command opens the bundled sample, with or without screenshot options") {
  CHECK_FALSE(std::get<GuiRequest>(run({}).outcome).file.has_value());
  const auto request = std::get<GuiRequest>(run({"--screenshot", "s.png"}).outcome);
  CHECK_FALSE(request.file.has_value());
  CHECK(request.screenshot == std::filesystem::path("s.png"));
  const auto paused = std::get<GuiRequest>(run({"--frame", "12.5", "--pause"}).outcome);
  CHECK_FALSE(paused.file.has_value());
  CHECK(paused.frame == 12.5);
  CHECK(paused.pause);
}

TEST_CASE("open plays a clip on a rig read from files, or on the rig it makes") {
  const auto request =
      std::get<GuiRequest>(run({"open", "m.off", "--skel", "m.skel", "--weights", "m.weights",
                                "--anim", "walk.a3d", "--frame", "7", "--pause"})
                               .outcome);
  CHECK(request.skel == std::filesystem::path("m.skel"));
  CHECK(request.weights == std::filesystem::path("m.weights"));
  CHECK(request.anim == std::filesystem::path("walk.a3d"));
  CHECK(request.frame == 7.0);
  CHECK(request.pause);
  CHECK(std::get<GuiRequest>(run({"open", "m.off", "--rig", "--anim", "walk.a3d"}).outcome).anim ==
        std::filesystem::path("walk.a3d"));
  CHECK(run({"open", "m.off", "--skel", "m.skel"}).exit_code() == kExitUsage);
  CHECK(run({"open", "m.off", "--anim", "walk.a3d"}).exit_code() == kExitUsage);
  CHECK(run({"open", "m.off", "--rig", "--skel", "s", "--weights", "w"}).exit_code() == kExitUsage);
  const Run frame_alone = run({"open", "m.off", "--frame", "3"});
  CHECK(frame_alone.exit_code() == kExitUsage);
  CHECK(frame_alone.err.find("--frame needs an animation") != std::string::npos);
  CHECK(run({"open", "m.off", "--anim", "a.a3d", "--rig", "--frame", "x"}).exit_code() ==
        kExitUsage);
  CHECK(run({"--help"}).out.find("--anim CLIP.a3d") != std::string::npos);
}

}  // namespace a3d

namespace a3d {

TEST_CASE(
    "rig --json writes DIR/<name>.skel and reports counts, joints and timings under the documented "
    "keys") {
  test::ScratchDir dir;
  const Run result = run(
      {"rig", test::test_mesh("elephant.off").string(), "--out", (dir / "out").string(), "--json"});
  REQUIRE(result.exit_code() == kExitOk);
  const auto doc = nlohmann::json::parse(result.out);
  CHECK(doc.at("mesh").at("vertices") == 2775);
  CHECK(doc.at("mesh").at("faces") == 5558);
  // The grid comes from the body's thickness unless --resolution names one.
  CHECK(doc.at("params").at("resolution_rule") == "automatic");
  CHECK(doc.at("params").at("resolution").get<int>() >= 64);
  CHECK(doc.at("params").at("resolution").get<int>() <= 128);
  const auto& counts = doc.at("counts");
  CHECK(counts.at("roots") == 1);
  CHECK(counts.at("parts") == 1);
  CHECK(counts.at("body_parts") == 1);
  for (const char* key : {"weld_tolerance", "vertices_merged", "degenerate_faces_removed",
                          "duplicate_faces_removed", "unreferenced_vertices"}) {
    CAPTURE(key);
    CHECK(doc.at("cleanup").contains(key));
  }
  REQUIRE(doc.at("parts").size() == 1);
  CHECK(doc.at("parts").at(0).at("role") == "body");
  CHECK(doc.at("parts").at(0).at("faces") == 5558);
  CHECK(doc.at("parts").at(0).at("bone").is_null());
  for (const char* key :
       {"skeleton_points", "pruned_points", "joints", "bones", "end_joints", "junction_joints"}) {
    CAPTURE(key);
    CHECK(counts.at(key).get<int>() > 0);
  }
  CHECK(counts.at("pruned_points").get<int>() <= counts.at("skeleton_points").get<int>());
  const auto& joints = doc.at("joints");
  REQUIRE(joints.size() == counts.at("joints").get<std::size_t>());
  CHECK(joints.at(0).at("name") == "root");
  CHECK(joints.at(0).at("parent") == -1);
  CHECK(joints.at(1).at("position").size() == 3);
  for (const char* stage :
       {"voxelize", "distance_transform", "thinning", "pruning", "joints", "hierarchy", "total"}) {
    CAPTURE(stage);
    CHECK(doc.at("timings_ms").at(stage).get<double>() >= 0.0);
  }
  const Skeleton written = read_skeleton(dir / "out" / "elephant.skel");
  CHECK(written.joints.size() == joints.size());
}

TEST_CASE("rig takes its parameters and refuses impossible ones") {
  test::ScratchDir dir;
  const Run coarse =
      run({"rig", test::test_mesh("femur.off").string(), "--out", dir.path().string(),
           "--resolution", "64", "--threshold", "0.45", "--json"});
  REQUIRE(coarse.exit_code() == kExitOk);
  const auto doc = nlohmann::json::parse(coarse.out);
  CHECK(doc.at("params").at("resolution") == 64);
  CHECK(doc.at("params").at("threshold") == doctest::Approx(0.45));
  CHECK(run({"rig", test::test_mesh("femur.off").string(), "--threshold", "3"}).exit_code() ==
        kExitUsage);
  CHECK(run({"rig", test::test_mesh("femur.off").string(), "--resolution", "abc"}).exit_code() ==
        kExitUsage);
  CHECK(run({"rig", (test::test_data_dir() / "badinput" / "invalid.off").string()}).exit_code() ==
        kExitBadInput);
  CHECK(run({"rig", test::test_mesh("femur.off").string(), "--out", "/proc/no-such-place"})
            .exit_code() == kExitCannotWrite);
}

}  // namespace a3d

namespace a3d {

TEST_CASE("mrg --json gives the Reeb graph under the documented keys") {
  test::ScratchDir dir;
  const Run result = run({"mrg", test::test_mesh("knot.off").string(), "--json", "--graph-out",
                          (dir / "knot.obj").string()});
  REQUIRE(result.exit_code() == kExitOk);
  const auto doc = nlohmann::json::parse(result.out);
  CHECK(doc.at("mesh").at("faces") == 4160);
  CHECK(doc.at("params").at("levels") == 6);
  const auto& nodes = doc.at("nodes");
  REQUIRE(nodes.size() > 30);
  CHECK(nodes.at(0).at("position").size() == 3);
  CHECK(doc.at("edges").size() > 0);
  REQUIRE(doc.at("levels").size() == 7);
  CHECK(doc.at("levels").at(6).at("nodes") == nodes.size());
  CHECK(doc.at("levels").at(6).at("loops") == 1);  // the knot's one handle
  std::size_t inside = 0;
  for (const auto& node : nodes) inside += node.at("inside").get<bool>();
  CHECK(doc.at("nodes_inside") == inside);
  CHECK(inside < nodes.size());  // the thesis's point: MRG nodes leave a curved body
  CHECK(doc.at("timings_ms").at("total").get<double>() > 0.0);
  // The graph file holds the same nodes and edges.
  const LineGraph graph = read_line_graph(dir / "knot.obj");
  CHECK(graph.points.size() == nodes.size());
  CHECK(graph.edges.size() == doc.at("edges").size());
}

TEST_CASE("mrg refuses what it cannot do, with the right exit code") {
  CHECK(run({"mrg"}).exit_code() == kExitUsage);
  CHECK(run({"mrg", test::test_mesh("knot.off").string(), "--levels", "40"}).exit_code() ==
        kExitUsage);
  const Run bad = run({"mrg", (test::test_data_dir() / "badinput" / "invalid.off").string()});
  CHECK(bad.exit_code() == kExitBadInput);
  CHECK(bad.err.find("invalid.off:6:") != std::string::npos);
  const Run text = run({"mrg", test::test_mesh("eight.off").string()});
  CHECK(text.exit_code() == kExitOk);
  CHECK(text.out.find("2 loops") != std::string::npos);
}

TEST_CASE("open takes comparison graphs and a viewport-only screenshot") {
  const auto outcome =
      run_command_line({"open", "m.off", "--graph", "a.obj", "--graph", "b.obj", "--viewport-only",
                        "--overlay", "graph,control", "--screenshot", "x.png"},
                       std::cout, std::cerr);
  const auto& request = std::get<GuiRequest>(outcome);
  CHECK(request.graphs == std::vector<std::filesystem::path>{"a.obj", "b.obj"});
  CHECK(request.viewport_only);
  CHECK(request.overlays == std::vector<Overlay>{Overlay::kGraph, Overlay::kControl});
}

TEST_CASE("every overlay's name reads back as that overlay, and --overlay refuses others") {
  for (const Overlay overlay : kOverlays) CHECK(parse_overlay(overlay_name(overlay)) == overlay);
  CHECK_FALSE(parse_overlay("skeleton"));
  std::ostringstream out, err;
  const auto outcome = run_command_line({"open", "m.off", "--overlay", "control,bones"}, out, err);
  CHECK(std::get<int>(outcome) == kExitUsage);
  CHECK(err.str().find("--overlay takes thinned, pruned, control, graph, wireframe, xray, "
                       "weights or artist, not 'bones'") != std::string::npos);
}

TEST_CASE("open --rig --select names the joint to select and --overlay takes weights") {
  const auto outcome = run_command_line(
      {"open", "m.off", "--rig", "--select", "knee_l", "--overlay", "weights,xray"}, std::cout,
      std::cerr);
  const auto& request = std::get<GuiRequest>(outcome);
  CHECK(request.rig);
  CHECK(request.select == "knee_l");
  CHECK(request.overlays == std::vector<Overlay>{Overlay::kWeights, Overlay::kXray});
  CHECK(std::get<GuiRequest>(run_command_line({"open", "m.off"}, std::cout, std::cerr))
            .select.empty());
  const Run help = run({"--help"});
  CHECK(help.out.find("--select JOINT") != std::string::npos);
  CHECK(help.out.find("weights (the selected joint") != std::string::npos);
}

}  // namespace a3d

namespace a3d {

TEST_CASE("rig writes the weights beside the skeleton, and pose bends the mesh with them") {
  test::ScratchDir dir;
  const std::string mesh = test::test_mesh("man.off").string();
  const Run rig = run({"rig", mesh, "--out", dir.path().string(), "--json"});
  REQUIRE(rig.exit_code() == kExitOk);
  const auto doc = nlohmann::json::parse(rig.out);
  const auto& weights = doc.at("weights");
  CHECK(weights.at("max_influences") == 4);
  CHECK(weights.at("avg_influences").get<double>() > 1.0);
  CHECK(weights.at("smoothness_energy").get<double>() > 0.0);
  CHECK(weights.at("bleed_fraction").get<double>() < 1e-3);
  CHECK(doc.at("timings_ms").contains("weights"));
  REQUIRE(std::filesystem::exists(dir / "man.weights"));

  // The first joint of a leg chain: the child of the root lowest along z.
  std::string knee;
  double lowest = 1e9;
  for (const auto& joint : doc.at("joints"))
    if (joint.at("parent") == 0 && joint.at("position").at(2).get<double>() < lowest) {
      lowest = joint.at("position").at(2).get<double>();
      knee = joint.at("name");
    }
  for (const char* method : {"lbs", "dqs"}) {
    CAPTURE(std::string(method));
    const std::string out = (dir / (std::string("bent-") + method + ".obj")).string();
    const Run pose = run({"pose", mesh, "--skel", (dir / "man.skel").string(), "--weights",
                          (dir / "man.weights").string(), "--rotate", knee + ":45,0,0", "--method",
                          method, "-o", out});
    REQUIRE(pose.exit_code() == kExitOk);
    MeshWarnings warnings;
    const RawMesh rest = read_raw_mesh(mesh, warnings);
    const RawMesh bent = read_raw_mesh(out, warnings);
    REQUIRE(bent.positions.size() == rest.positions.size());
    std::size_t moved = 0;
    for (std::size_t v = 0; v < rest.positions.size(); ++v)
      moved += bent.positions[v] != rest.positions[v];
    CHECK(moved > 500);                        // the leg
    CHECK(moved < rest.positions.size() / 2);  // not the body
  }
}

TEST_CASE("pose refuses what it cannot do, naming the problem") {
  test::ScratchDir dir;
  const std::string mesh = test::test_mesh("eight.off").string();
  REQUIRE(run({"rig", mesh, "--out", dir.path().string()}).exit_code() == kExitOk);
  const std::string skel = (dir / "eight.skel").string(),
                    weights = (dir / "eight.weights").string();
  CHECK(run({"pose", mesh, "--weights", weights, "-o", (dir / "x.obj").string()}).exit_code() ==
        kExitUsage);
  CHECK(run({"pose", mesh, "--skel", skel, "--weights", weights, "-o", mesh}).exit_code() ==
        kExitUsage);  // never over the input
  CHECK(run({"pose", mesh, "--skel", skel, "--weights", weights, "--rotate", "root:1,2", "-o",
             (dir / "x.obj").string()})
            .exit_code() == kExitUsage);
  const Run unknown = run({"pose", mesh, "--skel", skel, "--weights", weights, "--rotate",
                           "nosuch:10,0,0", "-o", (dir / "x.obj").string()});
  CHECK(unknown.exit_code() == kExitBadInput);
  CHECK(unknown.err.find("no joint 'nosuch'") != std::string::npos);
  test::write_text(dir / "bad.weights", "animate3d_weights 1\nvertices 1\njoints 1\njoint 0 zz\n");
  const Run bad = run({"pose", mesh, "--skel", skel, "--weights", (dir / "bad.weights").string(),
                       "-o", (dir / "x.obj").string()});
  CHECK(bad.exit_code() == kExitBadInput);
  CHECK(bad.err.find("bad.weights:4:") != std::string::npos);
  // Weights of another mesh do not fit.
  REQUIRE(run({"rig", test::test_mesh("knot.off").string(), "--out", dir.path().string()})
              .exit_code() == kExitOk);
  const Run other = run({"pose", mesh, "--skel", (dir / "knot.skel").string(), "--weights",
                         (dir / "knot.weights").string(), "-o", (dir / "x.obj").string()});
  CHECK(other.exit_code() == kExitBadInput);
  CHECK(other.err.find("does not fit") != std::string::npos);
}

}  // namespace a3d

namespace a3d {

TEST_CASE("anim info, bake and reduce work on the shipped sample clip") {
  test::ScratchDir dir;
  const std::string clip = (test::source_dir() / "assets" / "elephant.a3d").string();
  const std::string skel = (test::source_dir() / "assets" / "elephant.skel").string();
  const Run info = run({"anim", "info", clip, "--skel", skel, "--json"});
  REQUIRE(info.exit_code() == kExitOk);
  const auto doc = nlohmann::json::parse(info.out);
  CHECK(doc.at("kind") == "keyframes");
  CHECK(doc.at("frame_rate") == 24.0);
  CHECK(doc.at("frames") == 48);
  CHECK(doc.at("extrapolation") == "cycle");
  CHECK(doc.at("unknown_joints").empty());
  CHECK(doc.at("keys").get<int>() > 10);

  const std::string baked = (dir / "baked.a3d").string(), reduced = (dir / "reduced.a3d").string();
  REQUIRE(run({"anim", "bake", clip, "-o", baked}).exit_code() == kExitOk);
  const auto baked_doc = nlohmann::json::parse(run({"anim", "info", baked, "--json"}).out);
  CHECK(baked_doc.at("kind") == "frames");
  CHECK(baked_doc.at("keys") == 48 * baked_doc.at("joints").size());
  REQUIRE(run({"anim", "reduce", baked, "--tolerance", "0.001", "-o", reduced}).exit_code() ==
          kExitOk);
  const auto reduced_doc = nlohmann::json::parse(run({"anim", "info", reduced, "--json"}).out);
  CHECK(reduced_doc.at("kind") == "keyframes");
  CHECK(reduced_doc.at("keys").get<int>() < baked_doc.at("keys").get<int>() / 2);
}

TEST_CASE("anim refuses bad files and bad command lines") {
  test::ScratchDir dir;
  test::write_text(dir / "bad.a3d", "Animate3D2 1 keyframes\nframe_rate 0\n");
  const Run bad = run({"anim", "info", (dir / "bad.a3d").string()});
  CHECK(bad.exit_code() == kExitBadInput);
  CHECK(bad.err.find("bad.a3d:2: the frame rate") != std::string::npos);
  CHECK(run({"anim"}).exit_code() == kExitUsage);
  CHECK(run({"anim", "play", "x.a3d"}).exit_code() == kExitUsage);
  const std::string clip = (test::source_dir() / "assets" / "elephant.a3d").string();
  CHECK(run({"anim", "reduce", clip, "-o", (dir / "r.a3d").string()}).exit_code() == kExitUsage);
  CHECK(run({"anim", "bake", clip, "-o", clip}).exit_code() == kExitUsage);  // never over the input
  // A skeleton without the clip's joints is reported, not silently ignored.
  REQUIRE(run({"rig", test::test_mesh("eight.off").string(), "--out", dir.path().string()})
              .exit_code() == kExitOk);
  const Run other = run({"anim", "info", clip, "--skel", (dir / "eight.skel").string()});
  CHECK(other.exit_code() == kExitOk);
  CHECK(other.err.find("has no joint") != std::string::npos);
}

TEST_CASE("anim joints prints the posed joints; export-bvh writes a BVH that poses the same") {
  test::ScratchDir dir;
  const auto assets = test::source_dir() / "assets";
  const std::string clip_file = (assets / "elephant.a3d").string();
  const std::string skel_file = (assets / "elephant.skel").string();
  const Skeleton skeleton = read_skeleton(skel_file);
  const Clip clip = read_clip(clip_file);

  // --json: every joint, where evaluate_pose and posed_joint_positions put it.
  const Run json =
      run({"anim", "joints", clip_file, "--skel", skel_file, "--frame", "13", "--json"});
  REQUIRE(json.exit_code() == kExitOk);
  const auto doc = nlohmann::json::parse(json.out);
  REQUIRE(doc.at("joints").size() == skeleton.joints.size());
  Pose pose = Pose::rest(skeleton);
  evaluate_pose(bind_clip(clip, skeleton), 13.0, pose);
  const auto expected = posed_joint_positions(skeleton, pose);
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const auto& joint = doc.at("joints").at(j);
    CHECK(joint.at("name") == skeleton.joints[j].name);
    for (int axis = 0; axis < 3; ++axis)
      CHECK(joint.at("position").at(axis).get<double>() == expected[j][axis]);
  }
  // The trunk has swung between frames 1 and 13.
  const auto first = nlohmann::json::parse(
      run({"anim", "joints", clip_file, "--skel", skel_file, "--frame", "1", "--json"}).out);
  CHECK(first.at("joints") != doc.at("joints"));
  // Text: one line per joint, name and three numbers.
  const Run text = run({"anim", "joints", clip_file, "--skel", skel_file, "--frame", "13"});
  REQUIRE(text.exit_code() == kExitOk);
  std::istringstream lines(text.out);
  std::size_t count = 0;
  for (std::string line; std::getline(lines, line); ++count) {
    std::istringstream fields(line);
    std::string name;
    double x = 0, y = 0, z = 0;
    REQUIRE(static_cast<bool>(fields >> name >> x >> y >> z));
    CHECK(name == skeleton.joints[count].name);
    CHECK(x == doctest::Approx(expected[count].x));
  }
  CHECK(count == skeleton.joints.size());

  // export-bvh: read back, the same joints at every frame.
  const std::string bvh = (dir / "elephant.bvh").string();
  const Run exported = run({"anim", "export-bvh", clip_file, "--skel", skel_file, "-o", bvh});
  REQUIRE(exported.exit_code() == kExitOk);
  CHECK(exported.out.find("43 joints") != std::string::npos);
  CHECK(exported.out.find("48 frames at 24 fps") != std::string::npos);
  const BvhMotion motion = read_bvh(bvh);
  CHECK(motion.frame_count == 48);
  CHECK(motion.frame_time == 1.0 / 24.0);
  for (int frame : {0, 12, 47}) {
    evaluate_pose(bind_clip(clip, skeleton), double(clip.first_frame + frame), pose);
    const auto ours = posed_joint_positions(skeleton, pose);
    const auto theirs = bvh_joint_positions(motion, frame);
    for (std::size_t b = 0; b < motion.joints.size(); ++b) {
      if (motion.joints[b].end_site) continue;
      const int j = skeleton.find(motion.joints[b].name);
      REQUIRE(j >= 0);
      CHECK(glm::length(theirs[b] - ours[std::size_t(j)]) < 1e-9);
    }
  }
}

TEST_CASE("anim joints and export-bvh refuse what they cannot do") {
  test::ScratchDir dir;
  const auto assets = test::source_dir() / "assets";
  const std::string clip = (assets / "elephant.a3d").string();
  const std::string skel = (assets / "elephant.skel").string();
  CHECK(run({"anim", "joints", clip, "--frame", "1"}).exit_code() == kExitUsage);  // no --skel
  CHECK(run({"anim", "joints", clip, "--skel", skel}).exit_code() == kExitUsage);  // no --frame
  CHECK(run({"anim", "joints", clip, "--skel", skel, "--frame", "x"}).exit_code() == kExitUsage);
  CHECK(run({"anim", "export-bvh", clip, "--skel", skel}).exit_code() == kExitUsage);  // no -o
  CHECK(run({"anim", "export-bvh", clip, "--skel", skel, "-o", (dir / "a.a3d").string()})
            .exit_code() == kExitUsage);  // not .bvh
  CHECK(run({"anim", "export-bvh", clip, "-o", (dir / "a.bvh").string()}).exit_code() ==
        kExitUsage);  // no --skel
  test::write_text(dir / "bad.skel", "animate3d_skeleton 1\njoints two\n");
  const Run bad =
      run({"anim", "joints", clip, "--skel", (dir / "bad.skel").string(), "--frame", "1"});
  CHECK(bad.exit_code() == kExitBadInput);
  CHECK(bad.err.find("bad.skel:2:") != std::string::npos);
  const Run unwritable = run(
      {"anim", "export-bvh", clip, "--skel", skel, "-o", (dir / "no" / "such" / "a.bvh").string()});
  CHECK(unwritable.exit_code() == kExitCannotWrite);
  CHECK(!std::filesystem::exists(dir / "no"));
  // A skeleton without the clip's joints: warned, not fatal.
  REQUIRE(run({"rig", test::test_mesh("eight.off").string(), "--out", dir.path().string(),
               "--no-weights"})
              .exit_code() == kExitOk);
  const Run other = run({"anim", "export-bvh", clip, "--skel", (dir / "eight.skel").string(), "-o",
                         (dir / "eight.bvh").string()});
  CHECK(other.exit_code() == kExitOk);
  CHECK(other.err.find("has no joint") != std::string::npos);
  const Run help = run({"--help"});
  CHECK(help.out.find("anim joints") != std::string::npos);
  CHECK(help.out.find("anim export-bvh") != std::string::npos);
}

TEST_CASE("pose takes a clip's frame") {
  test::ScratchDir dir;
  const auto assets = test::source_dir() / "assets";
  const std::string out1 = (dir / "f1.obj").string(), out13 = (dir / "f13.obj").string();
  for (const auto& [frame, out] : {std::pair<std::string, std::string>{"1", out1}, {"13", out13}}) {
    REQUIRE(run({"pose", (assets / "elephant.off").string(), "--skel",
                 (assets / "elephant.skel").string(), "--weights",
                 (assets / "elephant.weights").string(), "--anim",
                 (assets / "elephant.a3d").string(), "--frame", frame, "-o", out})
                .exit_code() == kExitOk);
  }
  MeshWarnings warnings;
  const RawMesh a = read_raw_mesh(out1, warnings), b = read_raw_mesh(out13, warnings);
  CHECK(a.positions != b.positions);  // the trunk has swung
}

}  // namespace a3d

namespace a3d {

TEST_CASE("info reports which way is up: guessed for OFF, stated by the file, or the user's") {
  const auto up_of = [](std::vector<std::string> args) {
    const Run result = run(std::move(args));
    REQUIRE(result.exit_code() == kExitOk);
    return nlohmann::json::parse(result.out).at("up_axis");
  };
  const auto man = up_of({"info", test::test_mesh("man.off").string(), "--json"});
  CHECK(man.at("axis") == "z");
  CHECK(man.at("source") == "shape");
  CHECK(man.at("evidence").get<std::string>().find("contacts") != std::string::npos);
  const auto elephant = up_of({"info", test::test_mesh("elephant.off").string(), "--json"});
  CHECK(elephant.at("axis") == "y");
  const auto fbx =
      up_of({"info", test::assimp_model("FBX/animation_with_skeleton.fbx").string(), "--json"});
  CHECK(fbx.at("axis") == "y");
  CHECK(fbx.at("source") == "file");
  const auto smd = up_of({"info", test::assimp_model("SMD/WusonSMD.smd").string(), "--json"});
  CHECK(smd.at("axis") == "z");
  CHECK(smd.at("source") == "file");
  const auto user = up_of({"info", test::test_mesh("man.off").string(), "--json", "--up", "y"});
  CHECK(user.at("axis") == "y");
  CHECK(user.at("source") == "user");
  // As text too.
  const Run text = run({"info", test::test_mesh("man.off").string()});
  CHECK(text.out.find("up axis                 Z (shape:") != std::string::npos);
}

TEST_CASE("--up takes y or z on every command that reads a mesh") {
  for (const char* command : {"info", "rig", "open", "render", "export"}) {
    CAPTURE(std::string(command));
    const Run result = run({command, "man.off", "--up", "x", "-o", "out.glb"});
    CHECK(result.exit_code() == kExitUsage);
    CHECK(result.err.find("--up takes y or z, not 'x'") != std::string::npos);
  }
  const Run open = run({"open", "man.off", "--up", "z"});
  CHECK(std::get<GuiRequest>(open.outcome).up == UpAxis::kZ);
  CHECK_FALSE(std::get<GuiRequest>(run({"open", "man.off"}).outcome).up.has_value());
}

TEST_CASE("rig --json says which way the mesh stands; project new keeps the user's axis") {
  test::ScratchDir dir;
  const Run rig = run({"rig", test::test_mesh("elephant.off").string(), "--json", "--no-weights",
                       "--out", dir.path().string(), "--up", "z"});
  REQUIRE(rig.exit_code() == kExitOk);
  const auto report = nlohmann::json::parse(rig.out);
  CHECK(report.at("up_axis").at("axis") == "z");
  CHECK(report.at("up_axis").at("source") == "user");

  const std::string package = (dir / "man.a3dproj").string();
  REQUIRE(
      run({"project", "new", test::test_mesh("elephant.off").string(), "--up", "z", "-o", package})
          .exit_code() == kExitOk);
  const Run info = run({"project", "info", package, "--json"});
  REQUIRE(info.exit_code() == kExitOk);
  const auto saved = nlohmann::json::parse(info.out).at("up_axis");
  CHECK(saved.at("axis") == "z");
  CHECK(saved.at("source") == "project");
  // Without --up the package says nothing, and the shape decides when it opens.
  const std::string plain = (dir / "plain.a3dproj").string();
  REQUIRE(run({"project", "new", test::test_mesh("man.off").string(), "-o", plain}).exit_code() ==
          kExitOk);
  const auto guessed =
      nlohmann::json::parse(run({"project", "info", plain, "--json"}).out).at("up_axis");
  CHECK(guessed.at("axis") == "z");
  CHECK(guessed.at("source") == "shape");
}

}  // namespace a3d

namespace a3d {

TEST_CASE("rig --json labels every joint; --names gives label or Mixamo names to files and glTF") {
  test::ScratchDir dir;
  const std::string man = test::test_mesh("man.off").string();
  const Run rig = run({"rig", man, "--json", "--no-weights", "--out", dir.path().string()});
  REQUIRE(rig.exit_code() == kExitOk);
  const auto report = nlohmann::json::parse(rig.out);
  CHECK(report.at("labels").at("plan") == "biped");
  CHECK(report.at("labels").at("names") == "generic");
  int left_feet = 0;
  for (const auto& joint : report.at("joints")) {
    CHECK(joint.contains("label"));
    CHECK(joint.contains("side"));
    if (joint.at("label") == "foot" && joint.at("side") == "left") {
      ++left_feet;
      CHECK(joint.at("position").at(0).get<double>() > 0.0);  // this man's left is +X
    }
  }
  CHECK(left_feet > 0);

  const std::string out = (dir / "mixamo").string();
  REQUIRE(run({"rig", man, "--names", "mixamo", "--out", out}).exit_code() == kExitOk);
  const Skeleton skeleton = read_skeleton(dir / "mixamo" / "man.skel");
  CHECK(skeleton.find("mixamorig:Hips") >= 0);
  CHECK(skeleton.find("mixamorig:LeftUpLeg") >= 0);
  CHECK(run({"rig", man, "--names", "unreal"}).exit_code() == kExitUsage);

  // The export renames a generic rig for engines; our importer reads the names back.
  const std::string glb = (dir / "man.glb").string();
  REQUIRE(run({"rig", man, "--out", dir.path().string()}).exit_code() == kExitOk);
  REQUIRE(run({"export", man, "--skel", (dir / "man.skel").string(), "--weights",
               (dir / "man.weights").string(), "--names", "mixamo", "-o", glb})
              .exit_code() == kExitOk);
  const Run info = run({"info", glb, "--json"});
  REQUIRE(info.exit_code() == kExitOk);
  const auto imported = nlohmann::json::parse(info.out);
  std::vector<std::string> names;
  for (const auto& joint : imported.at("file_skeleton").at("joints"))
    names.push_back(joint.at("name"));
  CHECK(std::find(names.begin(), names.end(), "mixamorig:Hips") != names.end());
  CHECK(std::find(names.begin(), names.end(), "mixamorig:RightHand") != names.end());
}

}  // namespace a3d

namespace a3d {

TEST_CASE("retarget puts the CMU capture onto man.off's rig and reports the mapping as JSON") {
  test::ScratchDir dir;
  const std::string man = test::test_mesh("man.off").string();
  REQUIRE(run({"rig", man, "--no-weights", "--out", dir.path().string()}).exit_code() == kExitOk);
  const std::string skel = (dir / "man.skel").string(), clip = (dir / "walk.a3d").string();
  const std::string bvh = test::assimp_model("BVH/01_01.bvh").string();
  const Run result = run({"retarget", bvh, "--skel", skel, "--mesh", man, "-o", clip, "--json"});
  REQUIRE(result.exit_code() == kExitOk);
  const auto doc = nlohmann::json::parse(result.out);
  CHECK(doc.at("frames") == 2752);
  CHECK(doc.at("frame_rate").get<double>() == doctest::Approx(120.0).epsilon(1e-3));
  CHECK(doc.at("up_axis") == "z");
  CHECK(doc.at("mean_bone_angle_deg").get<double>() < 10.0);
  CHECK(doc.at("foot_sliding").at("planted_frames").get<int>() > 0);
  CHECK(doc.at("foot_sliding").at("mean_of_leg").get<double>() < 1e-3);
  bool pelvis_to_hips = false;
  for (const auto& entry : doc.at("mapping")) {
    CHECK(entry.contains("target"));
    CHECK(entry.contains("source"));
    pelvis_to_hips =
        pelvis_to_hips || (entry.at("target") == "root" && entry.at("source") == "Hips");
  }
  CHECK(pelvis_to_hips);
  // The clip is one frame per capture frame and plays on the rig.
  const Run info = run({"anim", "info", clip, "--skel", skel, "--json"});
  REQUIRE(info.exit_code() == kExitOk);
  CHECK(nlohmann::json::parse(info.out).at("frames") == 2752);
  // Without --mesh the skeleton's own shape says it stands on Z.
  const Run guessed = run({"retarget", bvh, "--skel", skel, "-o", clip, "--json", "--force"});
  REQUIRE(guessed.exit_code() == kExitOk);
  CHECK(nlohmann::json::parse(guessed.out).at("up_axis") == "z");
  // A map override, and the errors.
  test::write_text(dir / "map.txt", "limb4_2 -\n");
  const Run mapped = run({"retarget", bvh, "--skel", skel, "--map", (dir / "map.txt").string(),
                          "-o", (dir / "mapped.a3d").string(), "--json"});
  REQUIRE(mapped.exit_code() == kExitOk);
  const auto unmapped = nlohmann::json::parse(mapped.out).at("unmapped");
  CHECK(std::find(unmapped.begin(), unmapped.end(), "limb4_2") != unmapped.end());
  test::write_text(dir / "bad.bvh", "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n");
  const Run bad = run({"retarget", (dir / "bad.bvh").string(), "--skel", skel, "-o", clip});
  CHECK(bad.exit_code() == kExitBadInput);
  CHECK(bad.err.find("bad.bvh:4") != std::string::npos);
  CHECK(run({"retarget", bvh, "-o", clip}).exit_code() == kExitUsage);
}

}  // namespace a3d

namespace a3d {

TEST_CASE("info --json lists a scene file's animations with their frames, rate and joints") {
  struct Expected {
    const char* file;
    std::vector<std::tuple<std::string, int, double, int>> clips;  // name, frames, rate, joints
  };
  // As assimp reads them: DirectX ticks (4800 a second) state no frame rate, so 30 fps
  // (keys every 160 ticks: 100 and 30 keys); FBX's ticks are its frames (25 fps, 0 to 39).
  const std::vector<Expected> files = {
      {"X/BCN_Epileptic.X", {{"Epileptisch", 100, 30.0, 54}}},
      {"X/Testwuson.X",
       {{"Wuson_Run", 30, 30.0, 38}, {"Wuson_Walk", 109, 30.0, 38}, {"Wuson_Bind", 1, 30.0, 38}}},
      {"FBX/huesitos.fbx", {{"Armature|Action", 40, 25.0, 10}}},
  };
  for (const Expected& expected : files) {
    CAPTURE(expected.file);
    const Run result = run({"info", test::assimp_model(expected.file).string(), "--json"});
    REQUIRE(result.exit_code() == kExitOk);
    const auto list = nlohmann::json::parse(result.out).at("animations");
    REQUIRE(list.size() == expected.clips.size());
    for (std::size_t a = 0; a < list.size(); ++a) {
      const auto& [name, frames, rate, joints] = expected.clips[a];
      CHECK(list[a].at("name") == name);
      CHECK(list[a].at("frames") == frames);
      CHECK(list[a].at("rate").get<double>() == rate);
      CHECK(list[a].at("joints") == joints);
    }
  }
  // A mesh without animation lists none.
  const Run still = run({"info", test::assimp_model("MS3D/Wuson.ms3d").string(), "--json"});
  REQUIRE(still.exit_code() == kExitOk);
  CHECK(nlohmann::json::parse(still.out).at("animations").empty());
  // A skeleton with a clip and no mesh (a download without skin) is reported, not refused:
  // Hips turns a quarter about Z over a second, Spine rides along.
  test::ScratchDir dir;
  test::write_text(dir / "bare.gltf", R"({
  "asset": {"version": "2.0"},
  "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"name": "mixamorig:Hips", "children": [1]},
            {"name": "mixamorig:Spine", "translation": [0, 0.1, 0]}],
  "buffers": [{"byteLength": 40,
    "uri": "data:application/octet-stream;base64,AAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAAADzBDU/8wQ1Pw=="}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 8},
                  {"buffer": 0, "byteOffset": 8, "byteLength": 32}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR",
                 "min": [0], "max": [1]},
                {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC4"}],
  "animations": [{"name": "Take", "samplers": [{"input": 0, "output": 1}],
                  "channels": [{"sampler": 0, "target": {"node": 0, "path": "rotation"}}]}]
})");
  const Run bare = run({"info", (dir / "bare.gltf").string(), "--json"});
  REQUIRE(bare.exit_code() == kExitOk);
  const auto doc = nlohmann::json::parse(bare.out);
  CHECK(doc.at("faces") == 0);
  CHECK(doc.at("file_skeleton").at("joints").size() == 2);
  REQUIRE(doc.at("animations").size() == 1);
  CHECK(doc.at("animations")[0].at("name") == "Take");
  CHECK(doc.at("animations")[0].at("frames") == 31);
  CHECK(doc.at("animations")[0].at("joints") == 1);
  // Reading it as a mesh still says why it is none.
  const Run rig = run({"rig", (dir / "bare.gltf").string(), "--out", dir.path().string()});
  CHECK(rig.exit_code() == kExitBadInput);
}

TEST_CASE("retarget takes a scene file's clip, reports coverage, and refuses a plan mismatch") {
  test::ScratchDir dir;
  const std::string wuson = test::assimp_model("MS3D/Wuson.ms3d").string();
  REQUIRE(run({"rig", wuson, "--no-weights", "--out", dir.path().string()}).exit_code() == kExitOk);
  const std::string skel = (dir / "Wuson.skel").string(), clip = (dir / "walk.a3d").string();
  const std::string x = test::assimp_model("X/Testwuson.X").string();
  for (const char* pick : {"Wuson_Walk", "1"}) {
    CAPTURE(pick);
    const Run result = run({"retarget", x, "--clip", pick, "--skel", skel, "-o",
                            (dir / (std::string(pick) + ".a3d")).string(), "--json"});
    REQUIRE(result.exit_code() == kExitOk);
    const auto doc = nlohmann::json::parse(result.out);
    CHECK(doc.at("clip").at("name") == "Wuson_Walk");
    CHECK(doc.at("clip").at("index") == 1);
    CHECK(doc.at("frames") == 109);
    CHECK(doc.at("plan").at("target") == "quadruped");
    CHECK(doc.at("undriven").empty());
    CHECK(doc.at("mean_bone_angle_deg").get<double>() <= 10.0);
    std::set<std::string> chains;
    for (const auto& chain : doc.at("coverage")) {
      chains.insert(chain.at("chain").get<std::string>());
      CHECK(chain.at("joints").get<int>() > 0);
      CHECK(chain.at("source") == chain.at("chain"));
    }
    for (const char* chain : {"spine", "head", "tail", "leg.front.left", "leg.front.right",
                              "leg.hind.left", "leg.hind.right"})
      CHECK(chains.count(chain) == 1);
    CHECK(result.err.find("warning") == std::string::npos);
  }
  // A clip that is not there: exit 2, naming the file and listing the clips.
  const Run missing = run({"retarget", x, "--clip", "Wuson_Jump", "--skel", skel, "-o", clip});
  CHECK(missing.exit_code() == kExitBadInput);
  CHECK(missing.err.find("Testwuson.X") != std::string::npos);
  CHECK(missing.err.find("1 'Wuson_Walk'") != std::string::npos);
  // No animation at all.
  const Run none = run({"retarget", wuson, "--skel", skel, "-o", clip});
  CHECK(none.exit_code() == kExitBadInput);
  CHECK(none.err.find("Wuson.ms3d") != std::string::npos);
  // A human capture onto the four-legged Wuson: refused, naming both plans; forced, it runs
  // and says which of the Wuson's chains nothing drives.
  const std::string bvh = test::assimp_model("BVH/01_01.bvh").string();
  const Run refused = run({"retarget", bvh, "--skel", skel, "-o", clip});
  CHECK(refused.exit_code() == kExitBadInput);
  CHECK(refused.err.find("biped") != std::string::npos);
  CHECK(refused.err.find("quadruped") != std::string::npos);
  const Run forced = run({"retarget", bvh, "--skel", skel, "-o", clip, "--force", "--json"});
  REQUIRE(forced.exit_code() == kExitOk);
  const auto undriven = nlohmann::json::parse(forced.out).at("undriven");
  CHECK(std::find(undriven.begin(), undriven.end(), "leg.front.left") != undriven.end());
  CHECK(forced.err.find("warning: ") != std::string::npos);
  CHECK(forced.err.find("leg.front.left") != std::string::npos);
  const auto forced_doc = nlohmann::json::parse(forced.out);
  for (const auto& chain : forced_doc.at("coverage"))
    if (chain.at("chain") == "leg.front.left") CHECK(chain.at("source").is_null());
  // --clip means nothing to a BVH.
  CHECK(run({"retarget", bvh, "--clip", "0", "--skel", skel, "-o", clip}).exit_code() ==
        kExitBadInput);
}

namespace {

TEST_CASE("rig --fingers: finger chains labelled with segments and tips, or none with off") {
  test::ScratchDir dir;
  const std::string mesh = (dir / "figure.off").string();
  write_mesh(mesh, test::make_fingered_figure(false));
  const Run on = run({"rig", mesh, "--out", dir.path().string(), "--no-weights", "--json"});
  REQUIRE(on.exit_code() == kExitOk);
  const auto doc = nlohmann::json::parse(on.out);
  CHECK(doc.at("params").at("fingers") == "auto");
  CHECK(doc.at("fingers").at("chains") == 10);
  CHECK(doc.at("fingers").at("hands").size() == 2);
  std::map<std::string, int> tips, segments;
  for (const auto& joint : doc.at("joints")) {
    const std::string label = joint.at("label");
    if (label != "thumb" && label != "index" && label != "middle" && label != "ring" &&
        label != "pinky")
      continue;
    const std::string key = label + "." + joint.at("side").get<std::string>();
    if (joint.contains("tip")) ++tips[key];
    if (joint.contains("segment")) segments[key] += joint.at("segment").get<int>();
  }
  CHECK(tips.size() == 10);  // five fingers on each side, one tip each
  for (const auto& [key, count] : tips) {
    CAPTURE(key);
    CHECK(count == 1);
    CHECK(segments[key] == 1 + 2 + 3);
  }
  CHECK(doc.at("timings_ms").at("fingers").get<double>() > 0.0);

  const Run off = run(
      {"rig", mesh, "--out", dir.path().string(), "--no-weights", "--json", "--fingers", "off"});
  REQUIRE(off.exit_code() == kExitOk);
  const auto plain = nlohmann::json::parse(off.out);
  CHECK(plain.at("fingers").at("chains") == 0);
  for (const auto& joint : plain.at("joints")) CHECK_FALSE(joint.contains("tip"));

  const Run bad = run({"rig", mesh, "--fingers", "some"});
  CHECK(bad.exit_code() == kExitUsage);
  CHECK(bad.err.find("--fingers takes auto or off, not 'some'") != std::string::npos);
}

// Per vertex and joint, the weight (0 where the vertex has none on it).
std::vector<float> dense_weights(const SkinWeights& weights, std::size_t joints) {
  std::vector<float> dense(weights.vertices.size() * joints, 0.0f);
  for (std::size_t v = 0; v < weights.vertices.size(); ++v)
    for (int k = 0; k < weights.vertices[v].count(); ++k)
      dense[v * joints + std::size_t(weights.vertices[v].joint[std::size_t(k)])] =
          weights.vertices[v].weight[std::size_t(k)];
  return dense;
}

}  // namespace

TEST_CASE(
    "--file-rig takes a rigged file's skeleton, weights and clip; its export gives them back") {
  test::ScratchDir dir;
  const std::filesystem::path fbx = test::assimp_model("FBX/animation_with_skeleton.fbx");
  const std::filesystem::path first = dir / "first.a3dproj", glb = dir / "exported.glb",
                              second = dir / "second.a3dproj", ours = dir / "ours.a3dproj";
  const Run made = run({"project", "new", fbx.string(), "--file-rig", "-o", first.string()});
  REQUIRE(made.exit_code() == kExitOk);
  CHECK(made.out.find("17 joints, 1 clips") != std::string::npos);
  REQUIRE(run({"export", first.string(), "-o", glb.string()}).exit_code() == kExitOk);
  REQUIRE(run({"project", "new", glb.string(), "--file-rig", "-o", second.string()}).exit_code() ==
          kExitOk);
  // Our own export brings its rig and clip back unasked.
  REQUIRE(run({"project", "new", glb.string(), "-o", ours.string()}).exit_code() == kExitOk);

  const LoadedProject a = load_project(first), b = load_project(second), c = load_project(ours);
  for (const LoadedProject* p : {&a, &b, &c}) {
    REQUIRE(p->project.skeleton);
    REQUIRE(p->project.weights);
    REQUIRE(p->project.clips.size() == 1);
    CHECK(p->problems.empty());
  }
  const Skeleton& sa = *a.project.skeleton;
  double size = 0.0;
  for (const Joint& joint : sa.joints)
    size = std::max(size, glm::length(joint.position - sa.joints[0].position));
  for (const LoadedProject* p : {&b, &c}) {
    const Skeleton& sb = *p->project.skeleton;
    REQUIRE(sb.joints.size() == sa.joints.size());
    for (std::size_t j = 0; j < sa.joints.size(); ++j) {
      CHECK(sb.joints[j].name == sa.joints[j].name);
      CHECK(sb.joints[j].parent == sa.joints[j].parent);
      CHECK(glm::length(sb.joints[j].position - sa.joints[j].position) <= 1e-5 * size);
    }
    const std::vector<float> wa = dense_weights(*a.project.weights, sa.joints.size());
    const std::vector<float> wb = dense_weights(*p->project.weights, sa.joints.size());
    REQUIRE(wa.size() == wb.size());
    float worst = 0.0f;
    for (std::size_t i = 0; i < wa.size(); ++i) worst = std::max(worst, std::abs(wa[i] - wb[i]));
    CHECK(worst <= 1.0f / 255.0f);
    CHECK(p->project.clips[0].name == "Armature|ArmatureAction");
  }
  // The clip plays in both: frames, and joints carried well away from their rest.
  CHECK(a.project.clips[0].clip.frame_count() > 10);
  CHECK(b.project.clips[0].clip.frame_count() > 10);
  CHECK(test::clip_travel(sa, a.project.clips[0].clip) > 0.05 * size);
  CHECK(test::clip_travel(*b.project.skeleton, b.project.clips[0].clip) > 0.05 * size);
  CHECK(std::abs(test::clip_travel(sa, a.project.clips[0].clip) -
                 test::clip_travel(*b.project.skeleton, b.project.clips[0].clip)) <= 0.01 * size);
}

TEST_CASE("--file-rig refuses files without bones and other rigs, naming the file") {
  test::ScratchDir dir;
  const std::filesystem::path spider = test::assimp_model("FBX/spider.fbx");
  const Run boneless =
      run({"project", "new", spider.string(), "--file-rig", "-o", (dir / "s.a3dproj").string()});
  CHECK(boneless.exit_code() == kExitBadInput);
  CHECK(boneless.err.find("spider.fbx: the file has no bones") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "s.a3dproj"));
  const Run off = run({"project", "new", test::test_mesh("elephant.off").string(), "--file-rig",
                       "-o", (dir / "e.a3dproj").string()});
  CHECK(off.exit_code() == kExitBadInput);
  CHECK(off.err.find("elephant.off: the file has no bones") != std::string::npos);
  const Run both = run({"project", "new", spider.string(), "--file-rig", "--rig", "-o",
                        (dir / "b.a3dproj").string()});
  CHECK(both.exit_code() == kExitUsage);
  CHECK(both.err.find("--file-rig takes the file's rig") != std::string::npos);
  const Run open_both = run({"open", spider.string(), "--file-rig", "--rig"});
  CHECK(open_both.exit_code() == kExitUsage);
  const Run open = run({"open", spider.string(), "--file-rig", "--frame", "3"});
  REQUIRE(std::holds_alternative<GuiRequest>(open.outcome));
  CHECK(std::get<GuiRequest>(open.outcome).file_rig);
}

}  // namespace a3d
