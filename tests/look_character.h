// A small game character written as glTF by hand (JSON and buffer put together here, not by
// Animate3D's writer), for the look's round trip: two meshes ("Body", a capped tube, and
// "Hat", a box on its top) in nodes named "Character_Body" and "Character_Hat", both skinned
// by one skin of three joints (Hips, Spine, Head up the Y axis; HeadTop ends the head), with
// per-vertex normals and tangents, vertex colours with alpha (COLOR_0 VEC4), two texture
// coordinate sets on the body and one on the hat, two materials ("Skin": a base colour PNG
// read through TEXCOORD_0, the same image as its normal map, and as an emissive one through
// TEXCOORD_1; "Felt": red, half metal, rough 0.25, masked, double sided) and two clips
// ("Idle", "Wave").
//
// Every texture coordinate is a multiple of 1/16, so V's turn (1 - v) on reading and writing
// is exact and the values compare with ==.
#pragma once

#include "skeleton/skeleton.h"
#include "skeleton/skin_weights.h"

#include <array>
#include <filesystem>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <string>
#include <vector>

namespace a3d::test {

struct LookCharacterMesh {
  std::string name, node_name;
  int material = 0;
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec4> tangents;  // glTF's TANGENT (w: the bitangent's side)
  std::vector<glm::vec4> colors;
  std::vector<std::vector<glm::vec2>> uvs;  // as the file has them: V down
  std::vector<unsigned> indices;
  std::vector<std::array<int, 4>> joints;
  std::vector<std::array<float, 4>> weights;
};

struct LookCharacter {
  std::vector<LookCharacterMesh> meshes;  // Body, Hat
  std::string png;                        // the skin image's bytes
  std::string image_name = "character_skin.png";
  // The skin's three joints and the head's tail (a bone end, as Blender writes one).
  std::vector<std::string> joint_names = {"Hips", "Spine", "Head", "HeadTop"};
  std::vector<glm::vec3> joint_positions = {{0, 0, 0}, {0, 0.5f, 0}, {0, 1.0f, 0}, {0, 1.25f, 0}};
};

LookCharacter look_character();

// The character as a .gltf (buffer embedded as a data URI, image as a file beside it: URI
// `image_name`) and as a .glb (image in a buffer view).
std::string look_character_gltf(const LookCharacter& character);
std::string look_character_glb(const LookCharacter& character);

// Writes DIR/character.gltf, DIR/character_skin.png and DIR/character.glb, and the file's rig
// as Animate3D's DIR/character.skel and DIR/character.weights (the weights the file has).
void write_look_character(const std::filesystem::path& dir);

// The file's rig as ours: the three joints and, per vertex of the meshes in order, the file's
// weights.
Skeleton look_character_skeleton(const LookCharacter& character);
SkinWeights look_character_weights(const LookCharacter& character);

}  // namespace a3d::test
