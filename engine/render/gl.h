// OpenGL 3.3 core entry points. Mesa and the GL vendor-neutral dispatch library export every
// core function from libGL, so prototypes are enough and no loader library is needed.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
