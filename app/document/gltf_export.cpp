#include "app/document/gltf_export.h"

#include "engine/error.h"
#include "engine/media/image.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/quaternion.hpp>
#include <stdexcept>

namespace a3d {
namespace {

constexpr glm::dvec3 kUp{0.0, 1.0, 0.0};

// The node-local transform of joint j posed by `local` (see the header).
struct NodeTransform {
  glm::dvec3 translation;
  glm::dquat rotation;
  glm::dvec3 scale;
};

class NodeFrames {
 public:
  NodeFrames(const Skeleton& skeleton, std::vector<glm::dquat> rests)
      : skeleton_(skeleton), rests_(std::move(rests)) {}

  const glm::dquat& rest(int j) const { return rests_[std::size_t(j)]; }
  glm::dquat parent_rest(int j) const {
    const int parent = skeleton_.joints[std::size_t(j)].parent;
    return parent >= 0 ? rests_[std::size_t(parent)] : glm::dquat(1.0, 0.0, 0.0, 0.0);
  }
  glm::dvec3 offset(int j) const {
    const Joint& joint = skeleton_.joints[std::size_t(j)];
    return joint.parent >= 0 ? joint.position - skeleton_.joints[std::size_t(joint.parent)].position
                             : joint.position;
  }

  NodeTransform node(int j, const JointTransform& local) const {
    const glm::dquat inverse_parent = glm::inverse(parent_rest(j));
    const glm::dquat& q = rest(j);
    const glm::dmat3 rq = glm::mat3_cast(q);
    const glm::dmat3 scaled =
        glm::transpose(rq) * glm::dmat3(glm::scale(glm::dmat4(1.0), local.scale)) * rq;
    return {inverse_parent * (offset(j) + local.translation),
            glm::normalize(inverse_parent * local.rotation * q),
            glm::dvec3(scaled[0][0], scaled[1][1], scaled[2][2])};
  }

 private:
  const Skeleton& skeleton_;
  std::vector<glm::dquat> rests_;
};

// Whether the spans of `track` are all `mode` (the last key's span counts when the clip
// cycles, as it blends into the next repeat).
bool all_spans(const Track& track, const Clip& clip, Interpolation mode) {
  const std::size_t spans =
      clip.extrapolation == Extrapolation::kCycle ? track.keys.size() : track.keys.size() - 1;
  for (std::size_t k = 0; k < spans; ++k)
    if (track.keys[k].interpolation != mode) return false;
  return true;
}

// The frames a track is written at and the interpolation between them.
std::vector<int> channel_frames(const Track& track, const Clip& clip,
                                GltfInterpolation& interpolation) {
  interpolation = GltfInterpolation::kLinear;
  const bool inside = std::all_of(track.keys.begin(), track.keys.end(), [&](const Key& key) {
    return key.frame >= clip.first_frame && key.frame <= clip.last_frame;
  });
  std::vector<int> frames;
  if (track.keys.size() <= 1 || (inside && (all_spans(track, clip, Interpolation::kLinear) ||
                                            all_spans(track, clip, Interpolation::kConstant)))) {
    if (track.keys.size() > 1 && all_spans(track, clip, Interpolation::kConstant))
      interpolation = GltfInterpolation::kStep;
    frames.push_back(clip.first_frame);
    for (const Key& key : track.keys)
      if (key.frame > clip.first_frame && key.frame < clip.last_frame) frames.push_back(key.frame);
    if (clip.last_frame > clip.first_frame) frames.push_back(clip.last_frame);
  } else {
    for (int f = clip.first_frame; f <= clip.last_frame; ++f) frames.push_back(f);
  }
  return frames;
}

bool near(const glm::dvec3& a, const glm::dvec3& b) {
  return glm::length(a - b) <= 1e-9 * (1.0 + glm::length(b));
}

}  // namespace

std::vector<int> main_children(const Skeleton& skeleton) {
  const std::size_t n = skeleton.joints.size();
  std::vector<int> subtree(n, 1), main(n, -1);
  for (std::size_t j = n; j-- > 0;) {  // children after parents: sizes bubble up
    const int parent = skeleton.joints[j].parent;
    if (parent >= 0) subtree[std::size_t(parent)] += subtree[j];
  }
  for (std::size_t j = 0; j < n; ++j) {
    const int parent = skeleton.joints[j].parent;
    if (parent < 0) continue;
    const std::size_t p = std::size_t(parent);
    const int best = main[p];
    if (best < 0) {
      main[p] = int(j);
      continue;
    }
    const std::size_t b = std::size_t(best);
    const double length = skeleton.bone_length(int(j)), best_length = skeleton.bone_length(best);
    if (subtree[j] > subtree[b] || (subtree[j] == subtree[b] && length > best_length))
      main[p] = int(j);
  }
  return main;
}

std::vector<glm::dquat> joint_rest_rotations(const Skeleton& skeleton) {
  if (!skeleton.joints.empty() && skeleton.rest_rotations.size() == skeleton.joints.size())
    return skeleton.rest_rotations;
  const std::vector<int> main = main_children(skeleton);
  std::vector<glm::dquat> rests(skeleton.joints.size(), glm::dquat(1.0, 0.0, 0.0, 0.0));
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const Joint& joint = skeleton.joints[j];
    const glm::dquat parent =
        joint.parent >= 0 ? rests[std::size_t(joint.parent)] : glm::dquat(1.0, 0.0, 0.0, 0.0);
    rests[j] = parent;
    if (main[j] < 0) continue;
    const glm::dvec3 bone = skeleton.joints[std::size_t(main[j])].position - joint.position;
    const double length = glm::length(bone);
    if (!(length > 1e-12)) continue;
    const glm::dvec3 from = parent * kUp, to = bone / length;
    // glm::rotation picks an axis of its own for opposite vectors.
    rests[j] = glm::normalize(glm::rotation(from, to) * parent);
  }
  return rests;
}

glm::dvec3 z_up_to_y_up(const glm::dvec3& v) {
  return y_up_from(UpAxis::kZ, v);
}

JointTransform z_up_to_y_up(const JointTransform& transform) {
  // C R C^-1 with C the turn of -90 degrees about X; a diagonal scale swaps its y and z.
  const glm::dquat turn = glm::angleAxis(-glm::half_pi<double>(), glm::dvec3(1.0, 0.0, 0.0));
  return {z_up_to_y_up(transform.translation),
          glm::normalize(turn * transform.rotation * glm::inverse(turn)),
          glm::dvec3(transform.scale.x, transform.scale.z, transform.scale.y)};
}

namespace {

// The look's part of the scene: the file's normals, texture coordinates turned to glTF's V
// down, colours, materials, images and meshes. A look made for another mesh (a different
// vertex or triangle count) is left out with a warning rather than written wrong.
void add_look(const GltfExportInput& input, GltfScene& scene, GltfExportReport& report) {
  const RawMesh& mesh = *input.mesh;
  const std::size_t vertices = mesh.positions.size();
  if (!mesh.colors.empty() && mesh.colors.size() == vertices) {
    const MeshLook* look = input.look;
    const bool alpha = look && look->color_alpha.size() == vertices;
    for (std::size_t v = 0; v < vertices; ++v)
      scene.colors.emplace_back(mesh.colors[v], alpha ? look->color_alpha[v] : 1.0f);
    scene.color_alpha = alpha;
  }
  if (!input.look || input.look->empty()) return;
  const MeshLook& look = *input.look;
  bool fits = (look.normals.empty() || look.normals.size() == vertices) &&
              (look.tangents.empty() || look.tangents.size() == look.normals.size());
  for (const auto& set : look.uvs) fits = fits && set.size() == vertices;
  std::size_t covered_vertices = 0, covered_triangles = 0;
  for (const SourceMesh& part : look.meshes) {
    fits = fits && part.first_vertex == int(covered_vertices) &&
           part.first_triangle == int(covered_triangles) && part.vertex_count >= 0 &&
           part.triangle_count >= 0 &&
           (part.material >= -1 && part.material < int(look.materials.size()));
    covered_vertices += std::size_t(std::max(part.vertex_count, 0));
    covered_triangles += std::size_t(std::max(part.triangle_count, 0));
  }
  fits = fits && (look.meshes.empty() ||
                  (covered_vertices == vertices && covered_triangles == mesh.triangles.size()));
  if (!fits) {
    report.warnings.push_back(
        "the mesh's materials, texture coordinates and parts were read for another surface "
        "than the one exported; it is written as one mesh without them");
    return;
  }
  if (!look.normals.empty()) {
    scene.normals = look.normals;
    scene.tangents = look.tangents;
    if (input.z_up) {
      for (glm::vec3& n : scene.normals) n = glm::vec3(n.x, n.z, -n.y);
      for (glm::vec4& t : scene.tangents) t = glm::vec4(t.x, t.z, -t.y, t.w);  // a turn keeps w
    }
  }
  for (const auto& set : look.uvs) {
    std::vector<glm::vec2>& out = scene.uvs.emplace_back();
    out.reserve(set.size());
    for (const glm::vec2& uv : set) out.emplace_back(uv.x, 1.0f - uv.y);
  }
  // glTF takes PNG and JPEG as they are; a TGA, BMP, GIF or PSD map is decoded and written as
  // PNG, and one that cannot be decoded is left out.
  std::vector<int> image_of(look.textures.size(), -1);
  for (std::size_t i = 0; i < look.textures.size(); ++i) {
    MeshTexture image = look.textures[i];
    if (image.mime_type != "image/png" && image.mime_type != "image/jpeg") {
      const std::optional<Image> decoded = decode_image(
          reinterpret_cast<const std::uint8_t*>(image.bytes.data()), image.bytes.size());
      const std::vector<std::uint8_t> png =
          decoded ? encode_png(*decoded) : std::vector<std::uint8_t>{};
      if (png.empty()) {
        report.warnings.push_back("image '" + image.name + "' (" + image.mime_type +
                                  ") cannot be decoded; it is left out");
        continue;
      }
      image.bytes.assign(png.begin(), png.end());
      image.mime_type = "image/png";
      if (!image.name.empty())
        image.name = std::filesystem::path(image.name).replace_extension(".png").string();
    }
    image_of[i] = int(scene.images.size());
    scene.images.push_back(std::move(image));
  }
  scene.materials = look.materials;
  for (MeshMaterial& material : scene.materials)
    for (MeshTextureRef* ref : {&material.base_color_texture, &material.metallic_roughness_texture,
                                &material.normal_texture, &material.emissive_texture})
      if (ref->texture >= 0 && ref->texture < int(image_of.size()) &&
          image_of[std::size_t(ref->texture)] < 0)
        *ref = MeshTextureRef{};  // its image was left out above
      else if (ref->texture >= 0 && ref->texture < int(image_of.size()))
        ref->texture = image_of[std::size_t(ref->texture)];
  // Per material, the texture coordinate sets its textures read.
  std::vector<int> sets_needed(scene.materials.size(), 0);
  for (std::size_t m = 0; m < scene.materials.size(); ++m) {
    MeshMaterial& material = scene.materials[m];
    for (MeshTextureRef* ref : {&material.base_color_texture, &material.metallic_roughness_texture,
                                &material.normal_texture, &material.emissive_texture}) {
      if (ref->texture < 0) continue;
      if (ref->texture >= int(scene.images.size()) || ref->uv_set < 0 ||
          ref->uv_set >= int(scene.uvs.size())) {
        report.warnings.push_back("material '" + material.name +
                                  "': a texture without its image or texture coordinates is "
                                  "left out");
        *ref = MeshTextureRef{};
        continue;
      }
      sets_needed[m] = std::max(sets_needed[m], ref->uv_set + 1);
    }
  }
  for (const SourceMesh& source : look.meshes) {
    GltfMeshPart part;
    part.name = source.name;
    part.node_name = source.node_name;
    part.material = source.material;
    part.first_vertex = source.first_vertex;
    part.vertex_count = source.vertex_count;
    part.first_triangle = source.first_triangle;
    part.triangle_count = source.triangle_count;
    part.uv_sets = source.uv_sets < 0 ? int(scene.uvs.size())
                                      : std::min(source.uv_sets, int(scene.uvs.size()));
    // The validator wants every set a material reads on the primitive; a mesh without it
    // gets the set's zeros.
    if (part.material >= 0)
      part.uv_sets = std::max(part.uv_sets, sets_needed[std::size_t(part.material)]);
    if (part.name.empty()) part.name = input.mesh_name;
    scene.parts.push_back(std::move(part));
  }
}

}  // namespace

GltfScene build_gltf_scene(const GltfExportInput& input, GltfExportReport* report) {
  if (!input.mesh) throw Error(ErrorKind::kInternal, "glTF export needs a mesh");
  const RawMesh& mesh = *input.mesh;
  GltfExportReport local_report;
  GltfScene scene;
  scene.mesh_name = input.mesh_name;
  scene.positions = mesh.positions;
  if (input.z_up)
    for (glm::vec3& p : scene.positions) p = glm::vec3(p.x, p.z, -p.y);
  scene.triangles = mesh.triangles;
  scene.normals = area_weighted_normals(scene.positions, scene.triangles);
  add_look(input, scene, local_report);
  local_report.vertices = scene.positions.size();
  local_report.triangles = scene.triangles.size();

  if (input.skeleton) {
    if (!input.weights)
      throw Error(ErrorKind::kBadInput, "glTF export: a skeleton needs its weights");
    if (input.weights->vertices.size() != mesh.positions.size())
      throw Error(ErrorKind::kBadInput, "glTF export: the weights are for " +
                                            std::to_string(input.weights->vertices.size()) +
                                            " vertices, the mesh has " +
                                            std::to_string(mesh.positions.size()));
    Skeleton skeleton = *input.skeleton;
    if (input.z_up) {
      for (Joint& joint : skeleton.joints) joint.position = z_up_to_y_up(joint.position);
      const glm::dquat turn = glm::angleAxis(-glm::half_pi<double>(), glm::dvec3(1.0, 0.0, 0.0));
      for (glm::dquat& rest : skeleton.rest_rotations) rest = glm::normalize(turn * rest);
    }
    // Readers find bones by node name; an armature node named as a joint (a file's rig whose
    // root is its `Armature`) would take that joint's place.
    while (skeleton.find(scene.armature_name) >= 0) scene.armature_name += "_node";
    const NodeFrames frames(skeleton, joint_rest_rotations(skeleton));
    const int joint_count = int(skeleton.joints.size());
    for (int j = 0; j < joint_count; ++j) {
      const NodeTransform rest = frames.node(j, JointTransform{});
      const Joint& joint = skeleton.joints[std::size_t(j)];
      scene.joints.push_back({joint.name, joint.parent, rest.translation, rest.rotation});
      const glm::dmat4 bind =
          glm::translate(glm::dmat4(1.0), joint.position) * glm::mat4_cast(frames.rest(j));
      scene.inverse_bind.push_back(glm::inverse(bind));
    }
    scene.vertex_joints.reserve(mesh.positions.size());
    scene.vertex_weights.reserve(mesh.positions.size());
    for (const VertexInfluences& influences : input.weights->vertices) {
      std::array<int, 4> joints{};
      std::array<float, 4> weights{};
      for (std::size_t k = 0; k < 4; ++k) {
        joints[k] = influences.joint[k];
        weights[k] = influences.weight[k];
        if (joints[k] >= joint_count)
          throw Error(ErrorKind::kBadInput, "glTF export: the weights name joint " +
                                                std::to_string(joints[k]) + " of a skeleton of " +
                                                std::to_string(joint_count));
      }
      normalize_gltf_weights(joints, weights);
      scene.vertex_joints.push_back(joints);
      scene.vertex_weights.push_back(weights);
    }

    for (const NamedClip& named : input.clips) {
      if (!named.clip) continue;
      const Clip& clip = *named.clip;
      GltfAnimation animation{named.name, {}};
      for (const Track& track : clip.tracks) {
        const int j = input.skeleton->find(track.joint);
        if (j < 0) {
          local_report.warnings.push_back("clip " + named.name + ": the skeleton has no joint '" +
                                          track.joint + "'; its track is left out");
          continue;
        }
        GltfInterpolation interpolation;
        const std::vector<int> frame_list = channel_frames(track, clip, interpolation);
        GltfChannel rotation{j, GltfPath::kRotation, interpolation, {}, {}};
        GltfChannel translation{j, GltfPath::kTranslation, interpolation, {}, {}};
        GltfChannel scale{j, GltfPath::kScale, interpolation, {}, {}};
        bool moves = false, scales = false;
        const NodeTransform rest = frames.node(j, JointTransform{});
        for (int f : frame_list) {
          JointTransform value = sample_track(track, clip, double(f));
          if (input.z_up) value = z_up_to_y_up(value);
          const NodeTransform node = frames.node(j, value);
          const float time = float(double(f - clip.first_frame) / clip.frame_rate);
          glm::dquat q = node.rotation;
          if (!rotation.values.empty()) {
            const glm::dvec4& previous = rotation.values.back();
            if (previous.x * q.x + previous.y * q.y + previous.z * q.z + previous.w * q.w < 0.0)
              q = -q;
          }
          rotation.times.push_back(time);
          rotation.values.emplace_back(q.x, q.y, q.z, q.w);
          translation.times.push_back(time);
          translation.values.emplace_back(node.translation, 0.0);
          scale.times.push_back(time);
          scale.values.emplace_back(node.scale, 0.0);
          moves = moves || !near(node.translation, rest.translation);
          scales = scales || !near(node.scale, glm::dvec3(1.0));
        }
        animation.channels.push_back(std::move(rotation));
        if (moves) animation.channels.push_back(std::move(translation));
        if (scales) animation.channels.push_back(std::move(scale));
      }
      if (animation.channels.empty()) {
        local_report.warnings.push_back("clip " + named.name +
                                        " animates no joint of the skeleton; it is left out");
        continue;
      }
      local_report.channels += animation.channels.size();
      scene.animations.push_back(std::move(animation));
    }
    local_report.joints = scene.joints.size();
    local_report.animations = scene.animations.size();
  }
  if (report) *report = std::move(local_report);
  return scene;
}

GltfExportReport export_gltf(const std::filesystem::path& file, const GltfExportInput& input) {
  GltfExportReport report;
  const GltfScene scene = build_gltf_scene(input, &report);
  write_gltf(file, scene);
  return report;
}

}  // namespace a3d
