// Closed triangle meshes with known volume and topology, built in code for the skeleton tests.
//
// Every mesh is outward-oriented (counter-clockwise seen from outside) and watertight unless
// its description says otherwise. Shapes made of several parts simply put the parts' triangles
// side by side (overlapping, not merged): the voxelizer must handle that.
#pragma once

#include "engine/raw_mesh.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <vector>

namespace a3d::test {

// An axis-aligned box.
RawMesh make_box(const glm::vec3& min, const glm::vec3& max);

// A closed cylinder from `a` to `b` with flat caps, `segments` around.
RawMesh make_cylinder(const glm::vec3& a, const glm::vec3& b, float radius, int segments = 48);

// A torus around the z axis through the origin: tube centre circle of radius `major`, tube
// radius `minor`.
RawMesh make_torus(float major, float minor, int major_segments = 64, int minor_segments = 24);

// Three boxes of `length` x 2`half_width` x 2`half_width` from the origin outwards in the xy
// plane, 120 degrees apart, overlapping at the centre.
RawMesh make_three_armed_star(float length, float half_width);

// Three arms of one closed, welded surface (genus 0), unlike make_three_armed_star's
// overlapping boxes: a triangular hub of side 2 `half_width` and thickness 2 `half_width` in
// the xy plane, an arm of `length` on each side face, ending in a pyramid. Faces are cut into a
// fine grid, so paths along mesh edges approximate geodesics.
RawMesh make_tripod(float length, float half_width, int subdivisions = 8);
// A welded capsule along x: the segment from (-length/2, 0, 0) to (length/2, 0, 0) swept by a
// ball of `radius`, with rings every `spacing` (or so) along the straight part, so skinning
// has vertices to move wherever a joint sits.
RawMesh make_capsule(float radius, float length, int segments = 32, float spacing = 0.05f);
// Two cylinders of `radius` meeting at the origin: one along +x, one along +y, each `length`
// long and overlapping the other at the corner.
RawMesh make_bent_tube(float length, float radius);

// A UV sphere, welded, `rings` bands from pole to pole.
RawMesh make_sphere(const glm::vec3& centre, float radius, int segments = 24, int rings = 12);

// A cylinder from `a` to `b` without caps (a sleeve, a tube open at both ends): one ring at
// each end, so it has two boundary loops and encloses nothing until they are capped.
RawMesh make_open_cylinder(const glm::vec3& a, const glm::vec3& b, float radius, int segments = 32);

// A single-sided rectangle (two triangles) with corner `corner` and sides `u` and `v`: a card.
RawMesh make_card(const glm::vec3& corner, const glm::vec3& u, const glm::vec3& v);

// A man-like figure, Y up, facing +Z, in T-pose with the palms forward: one closed, welded
// surface (the union of capsules and rounded boxes, meshed by marching tetrahedra on a grid that
// is finer around the hands), about 1.9 tall. Each hand has a palm, a thumb pointing up and four
// fingers of radius 0.011 fanned out in the palm's plane, with gaps between them from the
// knuckles on; with `mittens`, the four fingers are one flat paddle (the thumb stays apart).
// Known answers: the fingertips of the left hand (on +X) are `figure_fingertips(true)`, thumb
// first, then index to pinky; the right hand's mirror them in x.
RawMesh make_fingered_figure(bool mittens);
std::vector<glm::vec3> figure_fingertips(bool left);

// Every triangle with three vertices of its own, as exporters that split every vertex per face
// write them: the same surface, no vertex shared.
RawMesh split_every_face(const RawMesh& mesh);

// `a` followed by `b` (b's indices shifted), no welding.
RawMesh append(RawMesh a, const RawMesh& b);

// Every position mapped by the affine transform.
RawMesh transformed(RawMesh mesh, const glm::mat4& transform);

// Every triangle's orientation reversed (an inverted shell).
RawMesh inverted(RawMesh mesh);

}  // namespace a3d::test
