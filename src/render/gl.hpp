// OpenGL 3.3 core entry points. Mesa's libGL (GLVND) and libOSMesa both export them, so the
// renderer calls them directly and each executable links the GL library of its own kind.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
