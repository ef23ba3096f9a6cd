#include "engine/scene_import.h"

#include "engine/assimp_api.h"
#include "engine/gltf_import.h"
#include "engine/lowercase.h"
#include "engine/scene_graph.h"
#include "engine/shared_library.h"

#include <assimp/GltfMaterial.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>
#include <functional>
#include <glm/common.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec4.hpp>
#include <limits>
#include <map>
#include <new>
#include <optional>
#include <set>
#include <system_error>
#include <type_traits>
#include <unordered_map>

namespace a3d {

namespace {

glm::dmat4 to_glm(const aiMatrix4x4& m) {
  // aiMatrix4x4 is row-major (a1..a4 the first row); glm indexes [column][row].
  glm::dmat4 result;
  const ai_real* rows[4] = {&m.a1, &m.b1, &m.c1, &m.d1};
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column) result[column][row] = rows[row][column];
  return result;
}

glm::dvec3 to_glm(const aiVector3D& v) {
  return {v.x, v.y, v.z};
}

// Assimp's scene as a SceneGraph (scene_graph.h): the same nodes, meshes, bones, keys, and the
// materials with their images, which a file read from bytes cannot have beside it.
class GraphBuilder {
 public:
  GraphBuilder(const aiScene& scene, const std::filesystem::path& file, bool images_beside)
      : scene_(scene), file_(file), images_beside_(images_beside) {}

  SceneGraph build(bool with_meshes) {
    if (scene_.mRootNode == nullptr) fail("the file holds no scene");
    add_node(scene_.mRootNode, -1);
    if (with_meshes) {
      for (unsigned m = 0; m < scene_.mNumMaterials; ++m) graph_.materials.push_back(material(m));
      for (unsigned m = 0; m < scene_.mNumMeshes; ++m) {
        if (scene_.mMeshes[m] == nullptr) fail("mesh " + std::to_string(m) + " is missing");
        graph_.meshes.push_back(mesh(*scene_.mMeshes[m], m));
      }
    } else {
      // Motion needs only the bones' names.
      for (unsigned m = 0; m < scene_.mNumMeshes; ++m) {
        SceneGraphMesh& bones_only = graph_.meshes.emplace_back();
        const aiMesh* source = scene_.mMeshes[m];
        if (source == nullptr) continue;
        for (unsigned b = 0; b < source->mNumBones; ++b)
          if (source->mBones[b] != nullptr)
            bones_only.bones.push_back({source->mBones[b]->mName.C_Str(), glm::dmat4(1.0), {}});
      }
    }
    for (unsigned a = 0; a < scene_.mNumAnimations; ++a) {
      const aiAnimation* animation = scene_.mAnimations[a];
      if (animation == nullptr) fail("animation " + std::to_string(a) + " is missing");
      graph_.animations.push_back(keys_of(*animation, a));
    }
    return std::move(graph_);
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw MeshReadError(file_, 0, problem);
  }

  void add_node(const aiNode* node, int parent) {
    // A corrupt file could link a node twice; walking it again would never end.
    if (!seen_.insert(node).second)
      fail("the node hierarchy has a cycle at '" + std::string(node->mName.C_Str()) + "'");
    const int index = int(graph_.nodes.size());
    SceneGraphNode& ours = graph_.nodes.emplace_back();
    ours.name = node->mName.C_Str();
    ours.local = to_glm(node->mTransformation);
    aiVector3D scale, position;
    aiQuaternion rotation;
    node->mTransformation.Decompose(scale, rotation, position);
    ours.rest.translation = to_glm(position);
    ours.rest.rotation = glm::dquat(rotation.w, rotation.x, rotation.y, rotation.z);
    ours.rest.scale = to_glm(scale);
    ours.parent = parent;
    ours.meshes.assign(node->mMeshes, node->mMeshes + (node->mMeshes ? node->mNumMeshes : 0));
    if (parent >= 0) graph_.nodes[std::size_t(parent)].children.push_back(index);
    for (unsigned c = 0; c < node->mNumChildren; ++c) {
      if (node->mChildren[c] == nullptr) fail("a node has a missing child");
      add_node(node->mChildren[c], index);
    }
  }

  SceneGraphMesh mesh(const aiMesh& source, unsigned index) {
    const std::string label =
        "mesh " + std::to_string(index) +
        (source.mName.length ? " '" + std::string(source.mName.C_Str()) + "'" : "");
    const unsigned count = source.mNumVertices;
    if (source.mVertices == nullptr && count > 0) fail(label + " has no vertex positions");
    SceneGraphMesh mesh;
    mesh.name = source.mName.C_Str();
    auto floats = [&](const aiVector3D* values, std::vector<glm::vec3>& out) {
      if (values != nullptr)
        for (unsigned v = 0; v < count; ++v)
          out.emplace_back(values[v].x, values[v].y, values[v].z);
    };
    floats(source.mVertices, mesh.positions);
    floats(source.mNormals, mesh.normals);
    if (source.mTangents != nullptr && source.mBitangents != nullptr) {
      floats(source.mTangents, mesh.tangents);
      floats(source.mBitangents, mesh.bitangents);
    }
    if (const aiColor4D* colors = source.mColors[0])
      for (unsigned v = 0; v < count; ++v)
        mesh.colors.emplace_back(colors[v].r, colors[v].g, colors[v].b, colors[v].a);
    for (unsigned k = 0; k < AI_MAX_NUMBER_OF_TEXTURECOORDS; ++k) {
      const aiVector3D* uv = source.mTextureCoords[k];
      if (uv == nullptr) continue;
      mesh.uvs.resize(k + 1);
      for (unsigned v = 0; v < count; ++v) mesh.uvs[k].emplace_back(uv[v].x, uv[v].y);
    }
    if (source.mFaces == nullptr && source.mNumFaces > 0) fail(label + " has no face list");
    for (unsigned f = 0; f < source.mNumFaces; ++f) {
      const aiFace& face = source.mFaces[f];
      if (face.mNumIndices > 0 && face.mIndices == nullptr)
        fail(label + ": face " + std::to_string(f) + " has no corners");
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= count)
          fail(label + ": face " + std::to_string(f) + " uses vertex " +
               std::to_string(face.mIndices[k]) + " of " + std::to_string(count));
      }
      if (face.mNumIndices == 3) {
        mesh.triangles.push_back({face.mIndices[0], face.mIndices[1], face.mIndices[2]});
      } else if (face.mNumIndices < 3) {
        ++mesh.lines_and_points;
      } else {
        ++mesh.polygons_left;  // triangulation gave up on it
      }
    }
    for (unsigned b = 0; b < source.mNumBones; ++b) {
      const aiBone* bone = source.mBones[b];
      if (bone == nullptr) fail(label + ": bone " + std::to_string(b) + " is missing");
      if (bone->mNumWeights > 0 && bone->mWeights == nullptr)
        fail(label + ": bone '" + std::string(bone->mName.C_Str()) + "' has no weight list");
      SceneGraphBone& ours = mesh.bones.emplace_back();
      ours.name = bone->mName.C_Str();
      ours.offset = to_glm(bone->mOffsetMatrix);
      for (unsigned w = 0; w < bone->mNumWeights; ++w)
        ours.weights.emplace_back(bone->mWeights[w].mVertexId, bone->mWeights[w].mWeight);
    }
    mesh.material = source.mMaterialIndex < scene_.mNumMaterials &&
                            scene_.mMaterials[source.mMaterialIndex] != nullptr
                        ? int(source.mMaterialIndex)
                        : -1;
    return mesh;
  }

  SceneGraphAnimation keys_of(const aiAnimation& animation, unsigned a) const {
    SceneGraphAnimation ours;
    ours.name = animation.mName.C_Str();
    ours.ticks_per_second = animation.mTicksPerSecond;
    ours.duration = animation.mDuration;
    for (unsigned c = 0; c < animation.mNumChannels; ++c) {
      const aiNodeAnim* channel = animation.mChannels[c];
      if (channel == nullptr) fail("a channel of animation " + std::to_string(a) + " is missing");
      SceneGraphChannel& keys = ours.channels.emplace_back();
      keys.node = channel->mNodeName.C_Str();
      if (channel->mPositionKeys != nullptr)
        for (unsigned k = 0; k < channel->mNumPositionKeys; ++k)
          keys.positions.push_back(
              {channel->mPositionKeys[k].mTime, to_glm(channel->mPositionKeys[k].mValue)});
      if (channel->mRotationKeys != nullptr)
        for (unsigned k = 0; k < channel->mNumRotationKeys; ++k) {
          const aiQuaternion& q = channel->mRotationKeys[k].mValue;
          keys.rotations.push_back(
              {channel->mRotationKeys[k].mTime, glm::dquat(q.w, q.x, q.y, q.z)});
        }
      if (channel->mScalingKeys != nullptr)
        for (unsigned k = 0; k < channel->mNumScalingKeys; ++k)
          keys.scales.push_back(
              {channel->mScalingKeys[k].mTime, to_glm(channel->mScalingKeys[k].mValue)});
    }
    return ours;
  }

  // The graph's material for assimp's material `index`, its images in graph_.images.
  MeshMaterial material(unsigned index) {
    if (scene_.mMaterials[index] == nullptr) return {};
    const aiMaterial& source = *scene_.mMaterials[index];
    MeshMaterial material;
    aiString name;
    if (source.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) material.name = name.C_Str();
    auto color = [&](const char* key, unsigned type, unsigned slot, glm::vec4& out) {
      aiColor4D c;
      if (source.Get(key, type, slot, c) != AI_SUCCESS) return false;
      const glm::vec4 value(c.r, c.g, c.b, c.a);
      if (!std::isfinite(value.x + value.y + value.z + value.w)) return false;
      out = glm::clamp(value, 0.0f, 1.0f);
      return true;
    };
    auto number = [&](const char* key, unsigned type, unsigned slot, float& out) {
      ai_real value = 0;
      if (source.Get(key, type, slot, value) != AI_SUCCESS || !std::isfinite(value)) return false;
      out = float(value);
      return true;
    };
    glm::vec4 emissive(0.0f);
    const std::string extension = scene_file_extension(file_);
    if (extension == ".glb" || extension == ".gltf") {
      if (!color(AI_MATKEY_BASE_COLOR, material.base_color))
        color(AI_MATKEY_COLOR_DIFFUSE, material.base_color);
      material.base_color_texture = texture_slot(source, aiTextureType_BASE_COLOR);
      if (material.base_color_texture.texture < 0)
        material.base_color_texture = texture_slot(source, aiTextureType_DIFFUSE);
      number(AI_MATKEY_METALLIC_FACTOR, material.metallic);
      number(AI_MATKEY_ROUGHNESS_FACTOR, material.roughness);
      material.metallic_roughness_texture =
          texture_slot(source, AI_MATKEY_GLTF_PBRMETALLICROUGHNESS_METALLICROUGHNESS_TEXTURE);
      aiString mode;
      if (source.Get(AI_MATKEY_GLTF_ALPHAMODE, mode) == AI_SUCCESS) {
        const std::string_view text = mode.C_Str();
        material.alpha_mode = text == "MASK"    ? MeshAlphaMode::kMask
                              : text == "BLEND" ? MeshAlphaMode::kBlend
                                                : MeshAlphaMode::kOpaque;
      }
      number(AI_MATKEY_GLTF_ALPHACUTOFF, material.alpha_cutoff);
    } else {
      // Phong-style formats: the diffuse colour and map, no metal, and the roughness whose
      // Beckmann lobe matches the Phong exponent (Walter et al. 2007: alpha^2 = 2 / (s + 2)).
      color(AI_MATKEY_COLOR_DIFFUSE, material.base_color);
      float opacity = 1.0f;
      if (number(AI_MATKEY_OPACITY, opacity) && opacity >= 0.0f && opacity < 1.0f) {
        material.base_color.a = opacity;
        material.alpha_mode = MeshAlphaMode::kBlend;
      } else {
        material.base_color.a = 1.0f;
      }
      material.base_color_texture = texture_slot(source, aiTextureType_DIFFUSE);
      material.metallic = 0.0f;
      float shininess = 0.0f;
      if (number(AI_MATKEY_SHININESS, shininess) && shininess > 0.0f)
        material.roughness =
            std::clamp(float(std::sqrt(std::sqrt(2.0 / (shininess + 2.0)))), 0.0f, 1.0f);
    }
    material.normal_texture = texture_slot(source, aiTextureType_NORMALS);
    material.emissive_texture = texture_slot(source, aiTextureType_EMISSIVE);
    if (color(AI_MATKEY_COLOR_EMISSIVE, emissive)) material.emissive = glm::vec3(emissive);
    int two_sided = 0;
    if (source.Get(AI_MATKEY_TWOSIDED, two_sided) == AI_SUCCESS) material.double_sided = two_sided;
    material.metallic = std::clamp(material.metallic, 0.0f, 1.0f);
    material.roughness = std::clamp(material.roughness, 0.0f, 1.0f);
    material.alpha_cutoff = std::max(material.alpha_cutoff, 0.0f);
    return material;
  }

  // The material's first texture of `type`: its image (embedded, or read beside the file)
  // and its texture coordinate set; no image when it cannot be had (with a warning).
  MeshTextureRef texture_slot(const aiMaterial& source, aiTextureType type, unsigned slot = 0) {
    MeshTextureRef ref;
    aiString path;
    if (assimp_api().aiGetMaterialTexture(&source, type, slot, &path, nullptr, nullptr, nullptr,
                                          nullptr, nullptr, nullptr) != AI_SUCCESS ||
        path.length == 0)
      return ref;
    int uv_set = 0;
    if (source.Get(AI_MATKEY_UVWSRC(type, slot), uv_set) == AI_SUCCESS && uv_set >= 0 &&
        uv_set < int(AI_MAX_NUMBER_OF_TEXTURECOORDS))
      ref.uv_set = uv_set;
    ref.texture = texture_for(path.C_Str());
    return ref;
  }

  // The graph's image for a material's image reference, read once (what cannot be had says
  // why in its problem).
  int texture_for(const std::string& reference) {
    if (const auto found = texture_of_.find(reference); found != texture_of_.end())
      return found->second;
    const int index = int(graph_.images.size());
    texture_of_[reference] = index;
    graph_.images.emplace_back();
    auto warn = [&](const std::string& problem) {
      graph_.images[std::size_t(index)].problem = problem;
    };
    MeshTexture texture;
    std::string kind;  // the format hint or the file's extension
    if (const aiTexture* embedded = scene_.GetEmbeddedTexture(reference.c_str())) {
      if (embedded->mHeight != 0 || embedded->pcData == nullptr) {
        warn("image '" + reference + "' left out: it is embedded as raw texels, not PNG or JPEG");
        return index;
      }
      texture.bytes.assign(reinterpret_cast<const char*>(embedded->pcData), embedded->mWidth);
      texture.name = std::filesystem::path(embedded->mFilename.C_Str()).filename().string();
      kind = lowercase(std::string(embedded->achFormatHint, strnlen(embedded->achFormatHint, 4)));
    } else if (reference.starts_with("*")) {
      warn("image '" + reference + "' left out: the file embeds no such image");
      return index;
    } else if (!images_beside_) {
      warn("image '" + reference +
           "' left out: a file read from memory has no folder to find its images in");
      return index;
    } else {
      std::string name = reference;
      std::replace(name.begin(), name.end(), '\\', '/');  // Windows exporters' separators
      // Where the file says, relative to it; an absolute path (the artist's "D:/art/skin.jpg")
      // names another machine's disk, so only its file name is looked for beside the file.
      const bool absolute = name.starts_with("/") || (name.size() > 1 && name[1] == ':');
      const std::filesystem::path folder = file_.parent_path();
      std::vector<std::filesystem::path> candidates;
      if (!absolute) candidates = {folder / name, folder / percent_decoded(name)};
      candidates.push_back(folder / std::filesystem::path(name).filename());
      std::filesystem::path image;
      std::error_code error;
      for (const std::filesystem::path& candidate : candidates)
        if (image.empty() && std::filesystem::is_regular_file(candidate, error)) image = candidate;
      if (image.empty()) {
        warn("image '" + reference + "' left out: no such file beside it (" +
             candidates.back().string() + ")");
        return index;
      }
      std::ifstream stream(image, std::ios::binary);
      texture.bytes.assign(std::istreambuf_iterator<char>(stream), {});
      if (!stream.good() && !stream.eof()) {
        warn("image '" + reference + "' left out: it cannot be read");
        return index;
      }
      texture.name = image.filename().string();
      kind = scene_file_extension(image);
    }
    texture.mime_type = image_mime_type(texture.bytes, kind);
    if (texture.mime_type.empty()) {
      warn("image '" + reference +
           "' left out: it is none of PNG, JPEG, TGA, BMP, GIF and PSD (glTF takes PNG and JPEG; "
           "the others are turned into PNG)");
      return index;
    }
    graph_.images[std::size_t(index)].texture = std::move(texture);
    return index;
  }

  const aiScene& scene_;
  const std::filesystem::path& file_;
  bool images_beside_ = false;
  SceneGraph graph_;
  std::set<const aiNode*> seen_;
  std::unordered_map<std::string, int> texture_of_;  // image reference to graph_.images
};

class Import {
 public:
  Import() : api_(assimp_api()), properties_(api_.aiCreatePropertyStore()) {
    // Positions stay in the file's own coordinates: no up-axis rotation on the root, no pivot
    // helper nodes (which would show up as joints), no stand-in geometry drawn from a bare
    // skeleton.
    api_.aiSetImportPropertyInteger(properties_, AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, 1);
    api_.aiSetImportPropertyInteger(properties_, AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, 0);
    api_.aiSetImportPropertyInteger(properties_, AI_CONFIG_IMPORT_NO_SKELETON_MESHES, 1);
  }
  ~Import() {
    if (scene_) api_.aiReleaseImport(scene_);
    api_.aiReleasePropertyStore(properties_);
  }
  Import(const Import&) = delete;
  Import& operator=(const Import&) = delete;

  const aiScene* read_file(const std::string& file, unsigned flags) {
    scene_ = api_.aiImportFileExWithProperties(file.c_str(), flags, nullptr, properties_);
    return scene_;
  }
  const aiScene* read_bytes(std::string_view bytes, unsigned flags, const char* hint) {
    scene_ = api_.aiImportFileFromMemoryWithProperties(bytes.data(), unsigned(bytes.size()), flags,
                                                       hint, properties_);
    return scene_;
  }
  std::string error() const { return api_.aiGetErrorString(); }

 private:
  const AssimpApi& api_;
  aiPropertyStore* properties_;
  const aiScene* scene_ = nullptr;
};

// Triangulated and checked (indices in range, no dangling pointers), nothing joined or
// removed.
constexpr unsigned kImportFlags = aiProcess_Triangulate | aiProcess_ValidateDataStructure;

constexpr std::size_t kHeadBytes = 1 << 16;  // where a COLLADA file's <asset> block sits

// The up axis the file states, by its format's specification or its own setting.
std::optional<UpAxisChoice> stated_up_axis(const aiScene& scene, const std::string& extension,
                                           std::string_view head) {
  auto said = [](UpAxis axis, std::string evidence) {
    return std::optional<UpAxisChoice>(UpAxisChoice{axis, "file", std::move(evidence)});
  };
  if (extension == ".glb" || extension == ".gltf")
    return said(UpAxis::kY, "glTF 2.0 is Y-up by its specification");
  if (extension == ".fbx") {
    std::int32_t axis = -1, sign = 1;
    if (scene.mMetaData == nullptr || !scene.mMetaData->Get("UpAxis", axis)) return std::nullopt;
    scene.mMetaData->Get("UpAxisSign", sign);
    if ((axis != 1 && axis != 2) || sign < 0) return std::nullopt;  // X or down: not ours to show
    return said(axis == 1 ? UpAxis::kY : UpAxis::kZ,
                std::string("the FBX GlobalSettings say UpAxis ") + std::to_string(axis) +
                    (axis == 1 ? " (Y)" : " (Z)"));
  }
  if (extension == ".dae") {
    const std::size_t tag = head.find("<up_axis>");
    if (tag == std::string_view::npos)
      return said(UpAxis::kY, "COLLADA without <up_axis> is Y-up by its specification");
    const std::string_view value = head.substr(tag + 9, 6);
    if (value.starts_with("Y_UP")) return said(UpAxis::kY, "the COLLADA <up_axis> is Y_UP");
    if (value.starts_with("Z_UP")) return said(UpAxis::kZ, "the COLLADA <up_axis> is Z_UP");
    return std::nullopt;
  }
  if (extension == ".x") return said(UpAxis::kY, "DirectX files are Y-up by convention");
  if (extension == ".smd") return said(UpAxis::kZ, "Source SMD files are Z-up by convention");
  if (extension == ".ms3d") return said(UpAxis::kY, "MilkShape 3D files are Y-up by convention");
  // The formats of the programs and engines that write them, which are Z-up (Blender, 3ds Max,
  // the Quake and Doom engines) or Y-up (Blitz3D, LightWave, Ogre).
  if (extension == ".blend") return said(UpAxis::kZ, "Blender files are Z-up by convention");
  if (extension == ".3ds" || extension == ".ase")
    return said(UpAxis::kZ, "3ds Max files are Z-up by convention");
  if (extension == ".iqm")
    return said(UpAxis::kZ, "Inter-Quake Model files are Z-up by convention");
  if (extension == ".md5mesh") return said(UpAxis::kZ, "Doom 3 MD5 files are Z-up by convention");
  if (extension == ".b3d") return said(UpAxis::kY, "Blitz3D files are Y-up by convention");
  if (extension == ".lwo") return said(UpAxis::kY, "LightWave objects are Y-up by convention");
  if (extension == ".mesh.xml") return said(UpAxis::kY, "Ogre meshes are Y-up by convention");
  return std::nullopt;  // PLY, STL and COLLADA archives do not say
}

// Some damaged files make assimp ask for tens of gigabytes (a count read as 2^32); in the
// child that would push the whole machine into swap before the time limit. Its address space
// is capped at half the machine's memory, at least 4 GiB: far above what a real character
// needs (man-sized FBX: under 200 MiB). Not under AddressSanitizer, whose shadow memory
// reserves terabytes of address space.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kCapChildMemory = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kCapChildMemory = false;
#else
constexpr bool kCapChildMemory = true;
#endif
#else
constexpr bool kCapChildMemory = true;
#endif

std::uint64_t child_memory_cap_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page_size = ::sysconf(_SC_PAGESIZE);
  const std::uint64_t physical =
      pages > 0 && page_size > 0 ? std::uint64_t(pages) * std::uint64_t(page_size) : 0;
  return std::max<std::uint64_t>(physical / 2, std::uint64_t(4) << 30);
}

// What a reader that ran out of that memory says.
MeshReadError out_of_memory(const std::filesystem::path& file) {
  std::string problem = "cannot be read as ";
  problem.append(scene_format_name(file))
      .append(": the reader asked for more than ")
      .append(std::to_string(child_memory_cap_bytes() >> 30))
      .append(" GiB of memory; the file is probably damaged (a size or count far too large)");
  return MeshReadError(file, 0, problem);
}

// Fails unless assimp gave a scene; `motion`: a scene without meshes (only a skeleton and
// its animation) is wanted too.
void check_imported(const aiScene* scene, const Import& importer, const std::filesystem::path& file,
                    bool motion) {
  if (scene == nullptr) {
    std::string reason = importer.error();
    while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
    // Assimp's loaders catch their own exceptions and keep only the text.
    if (reason == std::bad_alloc().what()) throw out_of_memory(file);
    throw MeshReadError(file, 0,
                        "cannot be read as " + scene_format_name(file) +
                            (reason.empty() ? std::string() : ": " + reason));
  }
  if (!motion && (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw MeshReadError(file, 0,
                        "no meshes: the file has no surface to read (only cameras, lights or "
                        "animation)");
}

ImportedScene convert_or_fail(const aiScene* scene, const Import& importer,
                              const std::filesystem::path& file, std::string_view head,
                              MeshWarnings& warnings, bool images_beside) {
  check_imported(scene, importer, file, false);
  const SceneGraph graph = GraphBuilder(*scene, file, images_beside).build(true);
  ImportedScene result = imported_scene_from(graph, file, warnings);
  result.file_up_axis = stated_up_axis(*scene, scene_file_extension(file), head);
  return result;
}

SceneMotion convert_motion_or_fail(const aiScene* scene, const Import& importer,
                                   const std::filesystem::path& file, std::string_view head,
                                   MeshWarnings& warnings) {
  check_imported(scene, importer, file, true);
  const SceneGraph graph = GraphBuilder(*scene, file, false).build(false);
  SceneMotion result = scene_motion_from(graph, file, warnings);
  result.file_up_axis = stated_up_axis(*scene, scene_file_extension(file), head);
  return result;
}

// The surface (ImportedScene) or the motion (SceneMotion) of what assimp read.
template <typename Result>
Result convert_as(const aiScene* scene, const Import& importer, const std::filesystem::path& file,
                  std::string_view head, MeshWarnings& warnings, bool images_beside) {
  if constexpr (std::is_same_v<Result, SceneMotion>)
    return convert_motion_or_fail(scene, importer, file, head, warnings);
  else
    return convert_or_fail(scene, importer, file, head, warnings, images_beside);
}

void check_known(const std::filesystem::path& file) {
  if (!is_scene_file(file))
    throw MeshReadError(file, 0, "unsupported file type '" + scene_file_extension(file) + "'");
}

// Loads assimp for a file only it reads (glTF is read in this process without it). Called in
// the parent before the import's fork: a dlopen in the forked child of a threaded process
// could wait forever on a loader lock another thread held at the fork.
void load_assimp(const std::filesystem::path& file) {
  try {
    assimp_api();
  } catch (const SharedLibraryError& error) {
    throw MeshReadError(file, 0, error.what());
  }
}

template <typename Result>
Result import_file_here(const std::filesystem::path& file, MeshWarnings& warnings) {
  load_assimp(file);
  Import importer;
  const aiScene* scene = nullptr;
  try {
    scene = importer.read_file(file.string(), kImportFlags);
  } catch (const std::bad_alloc&) {
    throw out_of_memory(file);
  } catch (const std::exception& failure) {
    // Assimp catches its own errors; what escapes is the system's (a corrupt size asking
    // for more memory than there is).
    throw MeshReadError(file, 0,
                        "cannot be read as " + scene_format_name(file) + ": " + failure.what());
  }
  std::string head(kHeadBytes, '\0');
  std::ifstream stream(file, std::ios::binary);
  stream.read(head.data(), std::streamsize(head.size()));
  head.resize(std::size_t(std::max<std::streamsize>(stream.gcount(), 0)));
  return convert_as<Result>(scene, importer, file, head, warnings, true);
}

template <typename Result>
Result import_bytes_here(std::string_view bytes, const std::filesystem::path& file,
                         MeshWarnings& warnings) {
  if (bytes.size() > std::numeric_limits<unsigned>::max())
    throw MeshReadError(file, 0, "the file is over 4 GiB, more than assimp can read from memory");
  load_assimp(file);
  Import importer;
  const std::string hint = scene_file_extension(file).substr(1);
  const aiScene* scene = nullptr;
  try {
    scene = importer.read_bytes(bytes, kImportFlags, hint.c_str());
  } catch (const std::bad_alloc&) {
    throw out_of_memory(file);
  } catch (const std::exception& failure) {
    throw MeshReadError(file, 0,
                        "cannot be read as " + scene_format_name(file) + ": " + failure.what());
  }
  return convert_as<Result>(scene, importer, file, bytes.substr(0, kHeadBytes), warnings, false);
}

// ---------------------------------------------------------------------------------------
// Isolation. Assimp 5.2 crashes on some damaged files (a flipped byte in a .glb's JSON
// dereferences a null string) and its loaders have no time limit, so the import runs in a
// forked child that sends its result back through a pipe. A crash or a hang then costs the
// child, never the application, and becomes a MeshReadError like any other.

constexpr int kImportSeconds = 120;  // far above any real file (man-sized FBX: ~0.1 s)

class Writer {
 public:
  template <typename T>
  void put(const T& value) {
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  void put_string(const std::string& text) {
    put(std::uint64_t(text.size()));
    bytes_ += text;
  }
  template <typename T>
  void put_vector(const std::vector<T>& values) {
    put(std::uint64_t(values.size()));
    if (!values.empty())
      bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads what Writer wrote; false on anything short or inconsistent (a child that died
// half-way through writing).
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  bool get(T& value) {
    if (bytes_.size() - at_ < sizeof value) return false;
    std::memcpy(&value, bytes_.data() + at_, sizeof value);
    at_ += sizeof value;
    return true;
  }
  bool get_string(std::string& text) {
    std::uint64_t size = 0;
    if (!get(size) || bytes_.size() - at_ < size) return false;
    text.assign(bytes_.data() + at_, size);
    at_ += size;
    return true;
  }
  template <typename T>
  bool get_vector(std::vector<T>& values) {
    std::uint64_t size = 0;
    if (!get(size) || (bytes_.size() - at_) / sizeof(T) < size) return false;
    values.resize(size);
    if (size > 0) std::memcpy(values.data(), bytes_.data() + at_, size * sizeof(T));
    at_ += size * sizeof(T);
    return true;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  std::size_t at_ = 0;
};

enum class Outcome : std::uint8_t { kScene = 1, kError = 2 };

void put_up_axis(Writer& out, const std::optional<UpAxisChoice>& up) {
  out.put(std::uint8_t(up ? 1 + int(up->axis) : 0));
  if (up) out.put_string(up->evidence);
}

bool get_up_axis(Reader& in, std::optional<UpAxisChoice>& up) {
  std::uint8_t stated = 0;
  if (!in.get(stated) || stated > 2) return false;
  if (stated == 0) return true;
  up = UpAxisChoice{stated == 1 ? UpAxis::kY : UpAxis::kZ, "file", ""};
  return in.get_string(up->evidence);
}

bool get_strings(Reader& in, std::vector<std::string>& strings) {
  std::uint64_t count = 0;
  if (!in.get(count)) return false;
  for (std::uint64_t i = 0; i < count; ++i) {
    std::string text;
    if (!in.get_string(text)) return false;
    strings.push_back(std::move(text));
  }
  return true;
}

void put_strings(Writer& out, const std::vector<std::string>& strings) {
  out.put(std::uint64_t(strings.size()));
  for (const std::string& text : strings) out.put_string(text);
}

// The skeleton's bind frames and skin (FileSkeleton::rotations and weights).
void put_skin(Writer& out, const FileSkeleton& skeleton) {
  out.put_vector(skeleton.rotations);
  out.put_vector(skeleton.weights);
}

bool get_skin(Reader& in, FileSkeleton& skeleton, std::size_t vertices) {
  if (!in.get_vector(skeleton.rotations) || !in.get_vector(skeleton.weights) ||
      skeleton.rotations.size() != skeleton.names.size())
    return false;
  std::uint32_t previous = 0;
  for (const FileBoneWeight& w : skeleton.weights) {  // by vertex, on joints, in (0, 1]
    if (w.vertex < previous || w.vertex >= vertices || w.joint < 0 ||
        std::size_t(w.joint) >= skeleton.names.size() || !(w.weight > 0.0f && w.weight <= 1.0f))
      return false;
    previous = w.vertex;
  }
  return true;
}

void put_look(Writer& out, const MeshLook& look) {
  out.put_vector(look.normals);
  out.put_vector(look.tangents);
  out.put_vector(look.color_alpha);
  out.put(std::uint64_t(look.uvs.size()));
  for (const auto& set : look.uvs) out.put_vector(set);
  out.put(std::uint64_t(look.materials.size()));
  for (const MeshMaterial& m : look.materials) {
    out.put_string(m.name);
    for (const MeshTextureRef& ref :
         {m.base_color_texture, m.metallic_roughness_texture, m.normal_texture, m.emissive_texture})
      out.put(ref);
    out.put(m.base_color);
    out.put(m.emissive);
    out.put(glm::vec3(m.metallic, m.roughness, m.alpha_cutoff));
    out.put(std::uint8_t(m.alpha_mode));
    out.put(std::uint8_t(m.double_sided));
  }
  out.put(std::uint64_t(look.textures.size()));
  for (const MeshTexture& t : look.textures) {
    out.put_string(t.name);
    out.put_string(t.mime_type);
    out.put_string(t.bytes);
  }
  out.put(std::uint64_t(look.meshes.size()));
  for (const SourceMesh& m : look.meshes) {
    out.put_string(m.name);
    out.put_string(m.node_name);
    out.put(std::array<std::int32_t, 6>{m.material, m.first_vertex, m.vertex_count,
                                        m.first_triangle, m.triangle_count, m.uv_sets});
  }
}

// The look as put_look wrote it, and consistent with a mesh of `vertices` and `triangles`.
bool get_look(Reader& in, MeshLook& look, std::size_t vertices, std::size_t triangles) {
  std::uint64_t count = 0;
  if (!in.get_vector(look.normals) || !in.get_vector(look.tangents) ||
      !in.get_vector(look.color_alpha) || !in.get(count) ||
      (!look.tangents.empty() && look.tangents.size() != vertices) ||
      count > AI_MAX_NUMBER_OF_TEXTURECOORDS ||
      (!look.normals.empty() && look.normals.size() != vertices) ||
      (!look.color_alpha.empty() && look.color_alpha.size() != vertices))
    return false;
  look.uvs.resize(count);
  for (auto& set : look.uvs)
    if (!in.get_vector(set) || set.size() != vertices) return false;
  if (!in.get(count)) return false;
  for (std::uint64_t i = 0; i < count; ++i) {
    MeshMaterial& m = look.materials.emplace_back();
    glm::vec3 numbers;
    std::uint8_t mode = 0, sides = 0;
    if (!in.get_string(m.name) || !in.get(m.base_color_texture) ||
        !in.get(m.metallic_roughness_texture) || !in.get(m.normal_texture) ||
        !in.get(m.emissive_texture) || !in.get(m.base_color) || !in.get(m.emissive) ||
        !in.get(numbers) || !in.get(mode) || !in.get(sides) || mode > 2 || sides > 1)
      return false;
    m.metallic = numbers.x;
    m.roughness = numbers.y;
    m.alpha_cutoff = numbers.z;
    m.alpha_mode = MeshAlphaMode(mode);
    m.double_sided = sides != 0;
  }
  if (!in.get(count)) return false;
  for (std::uint64_t i = 0; i < count; ++i) {
    MeshTexture& t = look.textures.emplace_back();
    if (!in.get_string(t.name) || !in.get_string(t.mime_type) || !in.get_string(t.bytes))
      return false;
  }
  for (const MeshMaterial& m : look.materials)
    for (const MeshTextureRef& ref :
         {m.base_color_texture, m.metallic_roughness_texture, m.normal_texture, m.emissive_texture})
      if (ref.texture < -1 || ref.texture >= int(look.textures.size()) || ref.uv_set < 0)
        return false;
  if (!in.get(count)) return false;
  std::size_t next_vertex = 0, next_triangle = 0;  // the ranges follow each other
  for (std::uint64_t i = 0; i < count; ++i) {
    SourceMesh& m = look.meshes.emplace_back();
    std::array<std::int32_t, 6> numbers{};
    if (!in.get_string(m.name) || !in.get_string(m.node_name) || !in.get(numbers)) return false;
    m.material = numbers[0];
    m.first_vertex = numbers[1];
    m.vertex_count = numbers[2];
    m.first_triangle = numbers[3];
    m.triangle_count = numbers[4];
    m.uv_sets = numbers[5];
    if (m.material < -1 || m.material >= int(look.materials.size()) ||
        std::size_t(m.first_vertex) != next_vertex || m.vertex_count < 0 ||
        std::size_t(m.first_triangle) != next_triangle || m.triangle_count < 0 || m.uv_sets < -1 ||
        m.uv_sets > int(look.uvs.size()))
      return false;
    next_vertex += std::size_t(m.vertex_count);
    next_triangle += std::size_t(m.triangle_count);
  }
  return look.meshes.empty() || (next_vertex == vertices && next_triangle == triangles);
}

void encode_body(Writer& out, const ImportedScene& scene) {
  out.put_vector(scene.mesh.positions);
  out.put_vector(scene.mesh.colors);
  out.put_vector(scene.mesh.triangles);
  put_strings(out, scene.skeleton.names);
  out.put_vector(scene.skeleton.parents);
  out.put_vector(scene.skeleton.positions);
  put_skin(out, scene.skeleton);
  put_up_axis(out, scene.file_up_axis);
  put_look(out, scene.look);
}

bool decode_body(Reader& in, ImportedScene& scene) {
  return in.get_vector(scene.mesh.positions) && in.get_vector(scene.mesh.colors) &&
         in.get_vector(scene.mesh.triangles) && get_strings(in, scene.skeleton.names) &&
         in.get_vector(scene.skeleton.parents) && in.get_vector(scene.skeleton.positions) &&
         get_skin(in, scene.skeleton, scene.mesh.positions.size()) &&
         get_up_axis(in, scene.file_up_axis) &&
         get_look(in, scene.look, scene.mesh.positions.size(), scene.mesh.triangles.size()) &&
         scene.skeleton.parents.size() == scene.skeleton.names.size() &&
         scene.skeleton.positions.size() == scene.skeleton.names.size();
}

void encode_body(Writer& out, const SceneMotion& motion) {
  put_strings(out, motion.names);
  out.put_vector(motion.parents);
  out.put_vector(motion.rest);
  out.put(std::uint64_t(motion.animations.size()));
  for (const SceneAnimation& animation : motion.animations) {
    out.put_string(animation.name);
    out.put(animation.rate);
    out.put(std::int32_t(animation.frames));
    out.put(std::int32_t(animation.joints));
    out.put_vector(animation.local);
  }
  put_up_axis(out, motion.file_up_axis);
}

bool decode_body(Reader& in, SceneMotion& motion) {
  std::uint64_t count = 0;
  if (!get_strings(in, motion.names) || !in.get_vector(motion.parents) ||
      !in.get_vector(motion.rest) || !in.get(count))
    return false;
  const std::size_t joints = motion.names.size();
  if (motion.parents.size() != joints || motion.rest.size() != joints) return false;
  for (std::size_t j = 0; j < joints; ++j)  // parents first, one root
    if (motion.parents[j] >= int(j) || motion.parents[j] < -1 ||
        (motion.parents[j] == -1) != (j == 0))
      return false;
  for (std::uint64_t a = 0; a < count; ++a) {
    SceneAnimation animation;
    std::int32_t frames = 0, animated = 0;
    if (!in.get_string(animation.name) || !in.get(animation.rate) || !in.get(frames) ||
        !in.get(animated) || !in.get_vector(animation.local) || frames < 1 ||
        !(animation.rate > 0.0) || !std::isfinite(animation.rate) ||
        animation.local.size() != std::size_t(frames) * joints)
      return false;
    animation.frames = frames;
    animation.joints = animated;
    motion.animations.push_back(std::move(animation));
  }
  return get_up_axis(in, motion.file_up_axis);
}

template <typename Result>
std::string encode_result(const Result& result, const MeshWarnings& warnings) {
  Writer out;
  out.put(Outcome::kScene);
  put_strings(out, warnings);
  encode_body(out, result);
  return out.bytes();
}

std::string encode_error(const MeshReadError& error) {
  Writer out;
  out.put(Outcome::kError);
  out.put(std::int32_t(error.line()));
  out.put_string(error.problem());
  return out.bytes();
}

// The child's answer, rebuilt; a MeshReadError when it reported one.
template <typename Result>
Result decode(std::string_view bytes, const std::filesystem::path& file, MeshWarnings& warnings,
              const std::string& incomplete) {
  Reader in(bytes);
  Outcome outcome{};
  if (!in.get(outcome)) throw MeshReadError(file, 0, incomplete);
  if (outcome == Outcome::kError) {
    std::int32_t line = 0;
    std::string problem;
    if (!in.get(line) || !in.get_string(problem)) throw MeshReadError(file, 0, incomplete);
    throw MeshReadError(file, line, problem);
  }
  Result result;
  MeshWarnings received;
  const bool ok = outcome == Outcome::kScene && get_strings(in, received) &&
                  decode_body(in, result) && in.done();
  if (!ok) throw MeshReadError(file, 0, incomplete);
  warnings.insert(warnings.end(), received.begin(), received.end());
  return result;
}

void write_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t written = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return;  // the parent gave up; nothing left to tell
    done += std::size_t(written);
  }
}

std::string signal_name(int signal) {
  switch (signal) {
    case SIGSEGV:
      return "a segmentation fault";
    case SIGBUS:
      return "a bus error";
    case SIGABRT:
      return "an abort";
    case SIGFPE:
      return "an arithmetic fault";
    case SIGILL:
      return "an illegal instruction";
    case SIGKILL:
      return "being killed (out of memory?)";
    default:
      return "signal " + std::to_string(signal);
  }
}

template <typename Result>
Result import_isolated(const std::filesystem::path& file, MeshWarnings& warnings,
                       const std::function<Result(MeshWarnings&)>& import) {
  load_assimp(file);
  int fds[2];
  if (::pipe(fds) != 0) return import(warnings);  // no isolation to be had: read it here
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return import(warnings);
  }
  if (child == 0) {
    ::close(fds[0]);
    // A crash here is the damaged file's, not the application's: no crash report from the
    // parent's handlers (a test runner's, say), and no core dump left behind.
    for (const int signal : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL})
      std::signal(signal, SIG_DFL);
    const struct rlimit no_core = {0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    const std::uint64_t memory_cap = child_memory_cap_bytes();
    if (kCapChildMemory) {
      const struct rlimit capped = {rlim_t(memory_cap), rlim_t(memory_cap)};
      ::setrlimit(RLIMIT_AS, &capped);
    }
    std::string answer;
    try {
      MeshWarnings child_warnings;
      const Result result = import(child_warnings);
      answer = encode_result(result, child_warnings);
    } catch (const MeshReadError& error) {
      answer = encode_error(error);
    } catch (const std::bad_alloc&) {
      answer = encode_error(out_of_memory(file));
    } catch (const std::exception& error) {
      answer = encode_error(MeshReadError(file, 0, error.what()));
    }
    write_all(fds[1], answer);
    // No destructors, no atexit handlers: they belong to the parent's process.
    ::_exit(0);
  }
  ::close(fds[1]);

  std::string received;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kImportSeconds);
  bool timed_out = false;
  char buffer[1 << 16];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd wait_for{fds[0], POLLIN, 0};
    const int ready = ::poll(&wait_for, 1, int(std::min<long long>(left.count(), 1000)));
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    const ssize_t got = ::read(fds[0], buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;  // end of file: the child is done (or dead)
    received.append(buffer, std::size_t(got));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }

  const std::string reader = "the " + scene_format_name(file) + " reader";
  if (timed_out)
    throw MeshReadError(file, 0,
                        reader + " did not finish in " + std::to_string(kImportSeconds) +
                            " s; the file is probably damaged");
  if (WIFSIGNALED(status))
    throw MeshReadError(file, 0,
                        reader + " stopped with " + signal_name(WTERMSIG(status)) +
                            " on this file; it is probably damaged");
  return decode<Result>(received, file, warnings, reader + " stopped without a result");
}

}  // namespace

const std::vector<std::string>& scene_file_extensions() {
  static const std::vector<std::string> kExtensions = {
      ".glb", ".gltf", ".fbx", ".dae",     ".zae", ".x",   ".smd", ".ms3d",     ".ply",
      ".stl", ".iqm",  ".b3d", ".md5mesh", ".3ds", ".lwo", ".ase", ".mesh.xml", ".blend"};
  return kExtensions;
}

bool is_scene_file(const std::filesystem::path& file) {
  const std::vector<std::string>& known = scene_file_extensions();
  return std::find(known.begin(), known.end(), scene_file_extension(file)) != known.end();
}

namespace {

bool is_gltf(const std::filesystem::path& file) {
  const std::string extension = scene_file_extension(file);
  return extension == ".glb" || extension == ".gltf";
}

// glTF in this process (gltf_import.h), but for what only assimp reads (Draco).
template <typename Result>
std::optional<Result> read_gltf_here(std::string_view bytes, const std::filesystem::path& file,
                                     const SideFileReader* side_files, MeshWarnings& warnings) {
  if (!is_gltf(file) || gltf_needs_assimp(bytes, file)) return std::nullopt;
  if constexpr (std::is_same_v<Result, SceneMotion>)
    return parse_gltf_motion(bytes, file, side_files, warnings);
  else
    return parse_gltf(bytes, file, side_files, warnings);
}

// Blender's own files are read up to 2.79 (assimp's reader knows no later layout); a later
// one is refused by its version, which the header states ("BLENDER-v280"), rather than by
// what assimp makes of it.
void check_blend_version(std::string_view head, const std::filesystem::path& file) {
  if (scene_file_extension(file) != ".blend" || !head.starts_with("BLENDER") || head.size() < 12)
    return;
  const std::string_view version = head.substr(9, 3);
  if (!std::all_of(version.begin(), version.end(),
                   [](char c) { return std::isdigit((unsigned char)c); }))
    return;
  if (version > "279")
    throw MeshReadError(file, 0,
                        "a Blender " + std::string(1, version[0]) + "." +
                            std::string(version.substr(1)) +
                            " file: Blender files are read up to 2.79; export it from Blender "
                            "as glTF or FBX");
}

template <typename Result>
Result read_scene_as(const std::filesystem::path& file, MeshWarnings& warnings,
                     bool gltf_here = true) {
  check_known(file);
  // Assimp only says "unable to open file"; the system's reason is more use.
  std::error_code error;
  const auto size = std::filesystem::file_size(file, error);
  if (error) throw MeshReadError(file, 0, "cannot open: " + error.message());
  std::ifstream stream(file, std::ios::binary);
  if (!stream) throw MeshReadError(file, 0, "cannot open: permission denied or not a file");
  if (size == 0) throw MeshReadError(file, 0, "the file is empty");
  {
    char head[12] = {};
    stream.read(head, sizeof head);
    check_blend_version(std::string_view(head, std::size_t(stream.gcount())), file);
    stream.clear();
    stream.seekg(0);
  }
  if (gltf_here && is_gltf(file)) {
    std::string bytes(size, '\0');
    if (!stream.read(bytes.data(), std::streamsize(size)))
      throw MeshReadError(file, 0, "cannot read the whole file");
    const SideFileReader beside = side_files_beside(file);
    if (std::optional<Result> here = read_gltf_here<Result>(bytes, file, &beside, warnings))
      return std::move(*here);
  }
  return import_isolated<Result>(
      file, warnings, [&](MeshWarnings& w) { return import_file_here<Result>(file, w); });
}

}  // namespace

ImportedScene read_scene(const std::filesystem::path& file, MeshWarnings& warnings) {
  return read_scene_as<ImportedScene>(file, warnings);
}

SceneMotion parse_scene_motion_in_process(std::string_view bytes, const std::filesystem::path& file,
                                          MeshWarnings& warnings) {
  check_known(file);
  if (bytes.empty()) throw MeshReadError(file, 0, "the file is empty");
  check_blend_version(bytes.substr(0, 12), file);
  return import_bytes_here<SceneMotion>(bytes, file, warnings);
}

SceneJointPose scene_joint_pose(const glm::dmat4& m) {
  SceneJointPose pose;
  pose.translation = glm::dvec3(m[3]);
  glm::dmat3 basis(m);
  int flat = 0;  // axes scaled to nothing (a bone hidden by a zero scale)
  for (int c = 0; c < 3; ++c) {
    pose.scale[c] = glm::length(basis[c]);
    if (pose.scale[c] > 1e-12)
      basis[c] /= pose.scale[c];
    else
      ++flat;
  }
  if (flat >= 2) return pose;  // no direction left to read a rotation from
  for (int c = 0; c < 3 && flat == 1; ++c)
    if (pose.scale[c] <= 1e-12) basis[c] = glm::cross(basis[(c + 1) % 3], basis[(c + 2) % 3]);
  if (glm::determinant(basis) < 0.0) {  // a mirror: one negative scale, not a rotation
    pose.scale.x = -pose.scale.x;
    basis[0] = -basis[0];
  }
  // Orthonormal (a sheared or rounded basis is not a rotation), nearest the X and Y axes.
  const glm::dvec3 x = glm::normalize(basis[0]);
  glm::dvec3 y = basis[1] - glm::dot(basis[1], x) * x;
  if (glm::length(y) < 1e-12) return pose;
  y = glm::normalize(y);
  const glm::dmat3 rotation(x, y, glm::cross(x, y));
  pose.rotation = glm::normalize(glm::quat_cast(rotation));
  return pose;
}

glm::dmat4 scene_joint_matrix(const SceneJointPose& pose) {
  glm::dmat4 m = glm::mat4_cast(pose.rotation);
  for (int c = 0; c < 3; ++c) m[c] *= pose.scale[c];
  m[3] = glm::dvec4(pose.translation, 1.0);
  return m;
}

SceneMotion read_scene_motion(const std::filesystem::path& file, MeshWarnings& warnings) {
  return read_scene_as<SceneMotion>(file, warnings);
}

ImportedScene read_scene_with_assimp(const std::filesystem::path& file, MeshWarnings& warnings) {
  return read_scene_as<ImportedScene>(file, warnings, false);
}

SceneMotion read_scene_motion_with_assimp(const std::filesystem::path& file,
                                          MeshWarnings& warnings) {
  return read_scene_as<SceneMotion>(file, warnings, false);
}

SceneMotion parse_scene_motion(std::string_view bytes, const std::filesystem::path& file,
                               MeshWarnings& warnings) {
  check_known(file);
  if (bytes.empty()) throw MeshReadError(file, 0, "the file is empty");
  if (std::optional<SceneMotion> here = read_gltf_here<SceneMotion>(bytes, file, nullptr, warnings))
    return std::move(*here);
  return import_isolated<SceneMotion>(file, warnings, [&](MeshWarnings& w) {
    return parse_scene_motion_in_process(bytes, file, w);
  });
}

ImportedScene parse_scene(std::string_view bytes, const std::filesystem::path& file,
                          MeshWarnings& warnings) {
  check_known(file);
  if (bytes.empty()) throw MeshReadError(file, 0, "the file is empty");
  if (std::optional<ImportedScene> here =
          read_gltf_here<ImportedScene>(bytes, file, nullptr, warnings))
    return std::move(*here);
  return import_isolated<ImportedScene>(
      file, warnings, [&](MeshWarnings& w) { return parse_scene_in_process(bytes, file, w); });
}

ImportedScene parse_scene_in_process(std::string_view bytes, const std::filesystem::path& file,
                                     MeshWarnings& warnings) {
  check_known(file);
  if (bytes.empty()) throw MeshReadError(file, 0, "the file is empty");
  check_blend_version(bytes.substr(0, 12), file);
  return import_bytes_here<ImportedScene>(bytes, file, warnings);
}

}  // namespace a3d
