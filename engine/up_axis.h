// Which of a mesh's axes points up: +Y (glTF, OBJ from most tools, Maya) or +Z (Blender,
// 3ds Max, Source, 3D printing). The mesh's coordinates are never changed for it; the
// viewport, thumbnails and the glTF export's --up z turn the view or the output instead.
//
// Where the file says (glTF is Y-up by its specification, FBX's UpAxis setting, COLLADA's
// <up_axis>, a format's fixed convention) that wins; elsewhere (OFF, OBJ, PLY, STL) the axis
// is guessed from the shape (guess_up_axis, rule below); the user's choice (--up, View > Up
// Axis, saved with the project) overrides both.
#pragma once

#include "engine/raw_mesh.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace a3d {

enum class UpAxis { kY, kZ };

// "y" or "z", as --up, the JSON and project files spell it.
std::string_view up_axis_name(UpAxis axis);
// Reads "y" or "z" (either case); nullopt for anything else.
std::optional<UpAxis> parse_up_axis(std::string_view text);

// How the axis was decided, for `info --json` and the window: "file" (with what the file
// says in `evidence`), "shape" (the guess, with its reason), "user" or "project".
struct UpAxisChoice {
  UpAxis axis = UpAxis::kY;
  std::string source = "shape";
  std::string evidence;
};

// The up axis a standing figure's shape suggests. A figure's feet are what it stands on:
// for each candidate (+Y, +Z) the lowest 3% of the mesh along that axis is cut and its
// footprint (the surface within the slab, rasterised on a grid of 2% of the diagonal) is
// split into separate contacts. The candidate with two or more contacts and half as many again
// as the other's wins (two feet, four hooves, a spider's legs: a horse longer along Z than it
// is tall still stands on Y); otherwise the taller of Y and Z is up, Y on a tie within 5%
// (the convention OBJ and glTF share).
UpAxisChoice guess_up_axis(const RawMesh& mesh);

// The turn that stands a mesh with this up axis on +Y: identity for Y; for Z, -90 degrees
// about X, (x, y, z) -> (x, z, -y). What the viewport shows and what glTF export's --up z writes.
glm::mat4 y_up_from(UpAxis axis);
// The axis as a unit vector of the mesh's coordinates: (0, 1, 0) or (0, 0, 1).
glm::dvec3 up_vector(UpAxis axis);
glm::vec3 y_up_from(UpAxis axis, const glm::vec3& v);
glm::dvec3 y_up_from(UpAxis axis, const glm::dvec3& v);

}  // namespace a3d
