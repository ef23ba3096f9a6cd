// The Parts list's commands without a window: finding the open mesh's parts on the worker,
// choosing the body, the highlight, and picking the triangle under the pointer.
#include "app/gui/parts_panel.h"
#include "app/gui/application.h"
#include "app/gui/script.h"
#include "app/gui/viewport_tools.h"
#include "engine/mesh_io.h"

#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"
#include "tests/thrown_kind.h"

#include <doctest/doctest.h>
#include <chrono>
#include <thread>

namespace a3d {
namespace {

// A box with a small ball beside it: the box is the body, the ball is not joined to it.
RawMesh box_and_ball() {
  return test::append(test::make_box(glm::vec3(0.0f), glm::vec3(1.0f, 2.0f, 1.0f)),
                      test::make_sphere(glm::vec3(3.0f, 0.5f, 0.5f), 0.3f));
}

void wait_for_parts(AppState& state) {
  for (int i = 0; i < 5000 && !parts_current(state); ++i) {
    update_document_parts(state);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  REQUIRE(parts_current(state));
}

struct PartsApp {
  test::ScratchDir dir;
  AppState state;
  PartsApp() {
    state.settings_file = dir / "settings.json";
    write_mesh(dir / "box_and_ball.off", box_and_ball());
    REQUIRE(open_mesh(state, dir / "box_and_ball.off"));
    wait_for_parts(state);
  }
  const DocumentParts& parts() const { return *state.document->parts; }
};

}  // namespace

TEST_CASE("a file's triangles and the viewport's faces are given their parts") {
  RawMesh mesh = box_and_ball();
  const std::size_t box_triangles =
      test::make_box(glm::vec3(0.0f), glm::vec3(1.0f)).triangles.size();
  // A triangle with a repeated corner first: the file keeps it, the viewport's mesh does not,
  // so the faces after it are numbered one lower than the file's triangles.
  mesh.triangles.insert(mesh.triangles.begin(), {0, 0, 1});
  const DocumentParts parts = find_document_parts(mesh, {});
  REQUIRE(parts.model.parts.parts.size() == 2);
  REQUIRE(parts.part_of_triangle.size() == mesh.triangles.size());
  CHECK(parts.part_of_triangle[0] == 0);  // placed by its corners, on the box
  CHECK(parts.part_of_triangle[1] == 0);
  CHECK(parts.part_of_triangle.back() == 1);
  CHECK(parts.faces[0].size() == box_triangles);
  CHECK(parts.faces[0].front() == 0);
  CHECK(parts.faces[1].size() == mesh.triangles.size() - 1 - box_triangles);
  CHECK(parts.faces[1].back() == int(mesh.triangles.size()) - 2);
  CHECK(parts.model.roles.roles[0] == PartRole::kBody);
  CHECK(parts.model.roles.roles[1] != PartRole::kBody);

  PartRoleParams chosen;
  chosen.body = {1};
  CHECK(find_document_parts(mesh, chosen).model.roles.roles[1] == PartRole::kBody);
  chosen.body = {2};
  CHECK(test::thrown_kind([&] { find_document_parts(mesh, chosen); }) == ErrorKind::kUsage);
}

TEST_CASE("the triangle under the pointer is the nearest one the ray crosses") {
  ScreenProjector projector;  // identity: x, y in [-1, 1] onto 200 x 100, depth -1 nearest
  projector.size = {200.0f, 100.0f};
  const std::vector<glm::vec3> positions = {{-0.5f, -0.5f, 0.5f}, {0.5f, -0.5f, 0.5f},
                                            {0.0f, 0.5f, 0.5f},   {-0.5f, -0.5f, -0.5f},
                                            {0.5f, -0.5f, -0.5f}, {0.0f, 0.5f, -0.5f}};
  const std::vector<std::array<int, 3>> triangles = {{0, 1, 2}, {5, 4, 3}};
  CHECK(pick_triangle(projector, positions, triangles, {100, 50}) == 1);  // either facing
  CHECK(pick_triangle(projector, positions, {triangles[0]}, {100, 50}) == 0);
  CHECK(pick_triangle(projector, positions, triangles, {10, 10}) == -1);
}

TEST_CASE_FIXTURE(PartsApp, "the open mesh's parts are found on the worker and follow the body") {
  REQUIRE(parts().model.parts.parts.size() == 2);
  CHECK(parts().params.body.empty());
  CHECK(parts().model.roles.roles[0] == PartRole::kBody);
  CHECK(parts().model.roles.reasons[1].find("not joined") != std::string::npos);

  CHECK_FALSE(set_body_parts(state, {0, 2}));
  CHECK(state.log.entries().back().text.find("there is no part 2") != std::string::npos);
  CHECK(state.rig_params.body_parts.empty());
  REQUIRE(set_body_parts(state, {1, 1}));
  CHECK(state.rig_params.body_parts == std::vector<int>{1});
  CHECK_FALSE(parts_current(state));
  wait_for_parts(state);
  CHECK(parts().model.roles.roles[1] == PartRole::kBody);
  CHECK(parts().model.roles.reasons[1] == "chosen by the user");
  CHECK(parts().model.roles.roles[0] != PartRole::kBody);

  // The checkboxes: unticking the only body part is refused; ticking one adds it.
  CHECK_FALSE(set_part_in_body(state, 1, false));
  CHECK(state.rig_params.body_parts == std::vector<int>{1});
  REQUIRE(set_part_in_body(state, 0, true));
  CHECK(state.rig_params.body_parts == std::vector<int>{0, 1});
  REQUIRE(set_part_in_body(state, 1, false));
  CHECK(state.rig_params.body_parts == std::vector<int>{0});
  REQUIRE(set_body_parts(state, {}));
  // From the automatic rule, a tick starts the user's list from the rule's body.
  wait_for_parts(state);
  REQUIRE(set_part_in_body(state, 1, true));
  CHECK(state.rig_params.body_parts == std::vector<int>{0, 1});

  // The highlight: a script's hover wins over the list's row, which wins over the viewport.
  CHECK(highlighted_part(state) == -1);
  state.parts.viewport_hovered = 0;
  CHECK(highlighted_part(state) == 0);
  state.parts.list_hovered = 1;
  CHECK(highlighted_part(state) == 1);
  state.parts.script_hovered = 0;
  CHECK(highlighted_part(state) == 0);

  // Another model starts from the automatic body again.
  REQUIRE(open_mesh(state, dir / "box_and_ball.off"));
  update_document_parts(state);
  CHECK(state.rig_params.body_parts.empty());
  CHECK(highlighted_part(state) == -1);
  wait_for_parts(state);
  CHECK(parts().model.roles.roles[0] == PartRole::kBody);
}

TEST_CASE_FIXTURE(PartsApp, "scripts choose the body, check roles and highlight a part") {
  test::write_text(dir / "parts.txt",
                   "expect parts 2\nexpect part-role 0 body\nbody-parts 1\n"
                   "expect part-role 1 body\nexpect part-role 0 prop\nhover-part 1\n"
                   "expect part-bone 1 none\nbody-parts auto\nexpect part-role 0 body\n");
  ScriptRunner runner(read_script(dir / "parts.txt"));
  ScriptAction action;
  for (int i = 0; i < 5000; ++i) {
    update_document_parts(state);
    action = runner.step(state);
    if (action.kind != ScriptAction::Kind::kNone) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  CHECK(action.message == "");
  CHECK(action.kind == ScriptAction::Kind::kQuit);
  CHECK(state.parts.script_hovered == 1);
  CHECK(highlighted_part(state) == 1);

  test::write_text(dir / "no-part.txt", "hover-part 7\n");
  ScriptRunner failing(read_script(dir / "no-part.txt"));
  const ScriptAction failed = failing.step(state);
  CHECK(failed.kind == ScriptAction::Kind::kFailed);
  CHECK(failed.message.find("no-part.txt:1: there is no part 7") != std::string::npos);
  CHECK_THROWS_AS(parse_script("body-parts 0,x\n", "s.txt"), ScriptError);
  CHECK_THROWS_AS(parse_script("expect part-role 0 hat\n", "s.txt"), ScriptError);
  CHECK_THROWS_AS(parse_script("hover-part -1\n", "s.txt"), ScriptError);
}

}  // namespace a3d
