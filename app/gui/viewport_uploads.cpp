#include "app/gui/viewport_uploads.h"

#include "app/gui/application.h"
#include "app/gui/parts_panel.h"
#include "engine/media/image.h"

#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

namespace a3d {
namespace {

std::vector<glm::vec3> world_points(const CurveSkeleton& skeleton) {
  std::vector<glm::vec3> points;
  points.reserve(skeleton.points.size());
  for (const glm::ivec3& p : skeleton.points) points.emplace_back(skeleton.grid.center_world(p));
  return points;
}

// Comparison graphs in orange, green, then purple: as many as a reader tells apart.
void upload_graphs(const Document& document, SkeletonRenderer& renderer) {
  static constexpr glm::vec3 kColors[] = {
      {1.0f, 0.55f, 0.15f}, {0.25f, 0.85f, 0.45f}, {0.75f, 0.45f, 0.95f}};
  std::vector<GraphDrawing> drawings;
  for (std::size_t g = 0; g < document.graphs.size(); ++g) {
    GraphDrawing drawing;
    for (const glm::dvec3& p : document.graphs[g].graph.points) drawing.points.emplace_back(p);
    drawing.edges = document.graphs[g].graph.edges;
    drawing.color = kColors[g % std::size(kColors)];
    drawing.radius = 0.004f * document.report.bbox.diagonal();
    drawings.push_back(std::move(drawing));
  }
  renderer.set_graphs(drawings);
}

// The skeleton the file brought (an artist's rig), in a pink no other layer uses, so it can be
// compared with ours; the balls a little larger than a comparison graph's; posed where the rig
// shares its joints (artist_joint_positions).
void upload_artist_skeleton(const AppState& state, SkeletonRenderer& renderer) {
  const Document& document = *state.document;
  const FileSkeleton& skeleton = document.mesh.file_skeleton;
  GraphDrawing drawing;
  for (const glm::dvec3& p : artist_joint_positions(state)) drawing.points.emplace_back(p);
  for (std::size_t j = 0; j < skeleton.size(); ++j)
    if (skeleton.parents[j] >= 0) drawing.edges.emplace_back(skeleton.parents[j], int(j));
  drawing.color = kArtistSkeletonColor;
  drawing.radius = 0.005f * document.report.bbox.diagonal();
  renderer.set_artist_skeleton(drawing);
}

// The selected joint's weights as the surface's heat map; without a selection or weights the
// surface keeps its own colours.
void upload_weights(const AppState& state, SceneRenderer& renderer) {
  std::vector<float> scalars;
  if (state.document) scalars = joint_weight_scalars(*state.document, state.selected_joint);
  if (scalars.empty())
    renderer.clear_vertex_scalars();
  else
    renderer.set_vertex_scalars(scalars);
}

// The control skeleton where the animation has put it, or at rest.
void upload_skeleton(const AppState& state, SkeletonRenderer& renderer) {
  if (!state.document || !state.document->rig) return;
  const RigResult& rig = *state.document->rig;
  const Animation* animation = state.document->animation ? &*state.document->animation : nullptr;
  const bool posed = !state.edit_rest_pose && animation &&
                     animation->posed_joints.size() == rig.skeleton.joints.size();
  SkeletonDrawing drawing;
  for (std::size_t j = 0; j < rig.skeleton.joints.size(); ++j) {
    drawing.joints.emplace_back(posed ? animation->posed_joints[j]
                                      : rig.skeleton.joints[j].position);
    drawing.parents.push_back(rig.skeleton.joints[j].parent);
  }
  drawing.cut_links = rig.skeleton.cut_bones;
  drawing.joint_radius = 0.006f * state.document->report.bbox.diagonal();
  drawing.selected = state.selected_joint;
  renderer.set_skeleton(drawing);
}

// A rig read from files has no voxel skeletons; their layers are then simply empty.
void upload_rig(const AppState& state, SkeletonRenderer& renderer) {
  renderer.clear();
  if (!state.document) return;
  upload_graphs(*state.document, renderer);
  upload_artist_skeleton(state, renderer);
  if (!state.document->rig) return;
  const RigResult& rig = *state.document->rig;
  renderer.set_points(PointLayer::kThinned, world_points(rig.thinned));
  renderer.set_points(PointLayer::kPruned, world_points(rig.pruned));
  upload_skeleton(state, renderer);
}

// The skinned surface in the renderer's vertex order (corner copies follow their raw vertex);
// the rest surface when the weights could not move it.
void upload_posed_mesh(const Document& document, SceneRenderer& renderer, bool rest) {
  const LoadedMesh& mesh = document.mesh;
  const std::vector<glm::vec3>& raw =
      !rest && document.animation && !document.animation->posed_positions.empty()
          ? document.animation->posed_positions
          : mesh.raw.positions;
  std::vector<glm::vec3> positions;
  positions.reserve(mesh.raw_vertex_of.size());
  for (const int v : mesh.raw_vertex_of) positions.push_back(raw[std::size_t(v)]);
  renderer.update_positions(positions);
}

struct PointKeyHash {
  std::size_t operator()(const std::array<std::uint32_t, 6>& key) const {
    std::uint64_t h = 1469598103934665603ull;
    for (const std::uint32_t word : key) h = (h ^ word) * 1099511628211ull;
    return std::size_t(h);
  }
};

}  // namespace

SurfaceLook surface_look(const LoadedMesh& mesh, std::vector<std::string>* problems) {
  SurfaceLook surface;
  const MeshLook& look = mesh.look;
  const std::size_t raw_vertices = mesh.raw.positions.size();
  if (!look.uvs.empty() && look.uvs[0].size() == raw_vertices) {
    surface.uvs.reserve(mesh.raw_vertex_of.size());
    // MeshLook's V runs up; the images are uploaded top row first, so the renderer's runs down.
    for (const int v : mesh.raw_vertex_of) {
      const glm::vec2 uv = look.uvs[0][std::size_t(v)];
      surface.uvs.emplace_back(uv.x, 1.0f - uv.y);
    }
  }
  for (const MeshMaterial& material : look.materials) {
    // Only the base colour is drawn; other slots' textures wait for export.
    const MeshTextureRef& ref = material.base_color_texture;
    const bool drawable =
        ref.texture >= 0 && ref.texture < int(look.textures.size()) && ref.uv_set == 0;
    surface.materials.push_back({material.base_color, drawable ? ref.texture : -1});
  }
  for (const MeshTexture& texture : look.textures) {
    std::optional<Image> image = decode_image(
        reinterpret_cast<const std::uint8_t*>(texture.bytes.data()), texture.bytes.size());
    if (!image && problems)
      problems->push_back("texture '" + texture.name + "' could not be decoded; drawn without it");
    surface.textures.push_back(image ? std::move(*image) : Image{});
  }
  // Copies of one point (a UV seam, a material boundary) are shaded as one smooth surface,
  // unless the file gave them different normals (a crease). A file without a look is drawn
  // as it always was.
  if (look.empty()) return surface;
  std::vector<int> raw_group(raw_vertices);
  std::unordered_map<std::array<std::uint32_t, 6>, int, PointKeyHash> group_of;
  for (std::size_t v = 0; v < raw_vertices; ++v) {
    std::array<std::uint32_t, 6> key{};
    std::memcpy(key.data(), &mesh.raw.positions[v], sizeof(glm::vec3));
    if (look.normals.size() == raw_vertices)
      std::memcpy(key.data() + 3, &look.normals[v], sizeof(glm::vec3));
    raw_group[v] = group_of.try_emplace(key, int(v)).first->second;
  }
  // A group is named by one of its halfedge vertices.
  std::vector<int> first_vertex_of(raw_vertices, -1);
  surface.normal_groups.reserve(mesh.raw_vertex_of.size());
  for (std::size_t i = 0; i < mesh.raw_vertex_of.size(); ++i) {
    int& first = first_vertex_of[std::size_t(raw_group[std::size_t(mesh.raw_vertex_of[i])])];
    if (first < 0) first = int(i);
    surface.normal_groups.push_back(first);
  }
  if (!look.meshes.empty()) {
    // Each raw vertex's material, from the source mesh whose range holds it.
    std::vector<int> material_of(raw_vertices, -1);
    for (const SourceMesh& part : look.meshes) {
      const int material = part.material < int(look.materials.size()) ? part.material : -1;
      for (int v = part.first_vertex; v < part.first_vertex + part.vertex_count; ++v)
        if (v >= 0 && std::size_t(v) < raw_vertices) material_of[std::size_t(v)] = material;
    }
    surface.face_materials.reserve(mesh.mesh.n_faces());
    for (const auto face : mesh.mesh.faces()) {
      const auto corner = *mesh.mesh.cfv_begin(face);
      surface.face_materials.push_back(
          material_of[std::size_t(mesh.raw_vertex_of[std::size_t(corner.idx())])]);
    }
  }
  return surface;
}

bool upload_viewport_changes(const AppState& state, ViewportResources& viewport) {
  bool uploaded = false;
  if (viewport.uploaded_revision != state.document_revision) {
    uploaded = true;
    if (state.document) {
      viewport.renderer.set_mesh(state.document->mesh.mesh,
                                 !state.document->mesh.raw.colors.empty());
      viewport.renderer.set_look(surface_look(state.document->mesh));
    } else
      viewport.renderer.clear_mesh();
    viewport.uploaded_revision = state.document_revision;
    viewport.uploaded_rig_revision = -1;  // a new mesh drops its heat map; lay it again
    viewport.uploaded_pose_revision = -1;
    viewport.uploaded_highlight = -1;
  }
  viewport.renderer.set_up_axis(state.camera.up_axis());  // the grid under the figure

  if (viewport.uploaded_rig_revision != state.rig_revision) {
    uploaded = true;
    upload_rig(state, viewport.skeleton_renderer);
    upload_weights(state, viewport.renderer);
    viewport.uploaded_rig_revision = state.rig_revision;
    viewport.uploaded_pose_revision = -1;
  }
  // The rest pose shows as its own revision, so toggling it uploads once.
  const int pose_revision = state.edit_rest_pose ? -2
                            : state.document && state.document->animation
                                ? state.document->animation->pose_revision
                                : -1;
  if (viewport.uploaded_pose_revision != pose_revision && state.document) {
    uploaded = true;
    upload_posed_mesh(*state.document, viewport.renderer, state.edit_rest_pose);
    upload_skeleton(state, viewport.skeleton_renderer);
    upload_artist_skeleton(state, viewport.skeleton_renderer);
    viewport.uploaded_pose_revision = pose_revision;
  }

  if (const int part = highlighted_part(state); viewport.uploaded_highlight != part) {
    uploaded = true;
    if (part >= 0)
      viewport.renderer.set_highlighted_faces(state.document->parts->faces[std::size_t(part)]);
    else
      viewport.renderer.clear_highlight();
    viewport.uploaded_highlight = part;
  }
  return uploaded;
}

}  // namespace a3d
