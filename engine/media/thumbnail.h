// A small picture of a mesh drawn without OpenGL (the command line has no context): the
// surface from the viewport's default three-quarter view, standing on its up axis, shaded by
// its normals, over the viewport's background. For lists where a name alone does not say
// which model it is.
#pragma once

#include "engine/media/image.h"
#include "engine/raw_mesh.h"
#include "engine/up_axis.h"

namespace a3d {

Image render_thumbnail(const RawMesh& mesh, UpAxis up, int size = 96);

}  // namespace a3d
