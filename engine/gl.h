#pragma once
// The OpenGL 3.3 core API as loaded by glad (generated into the build tree).
#include <glad/gl.h>

#include "gl_loader.h"

namespace bsc::engine {

// Throws GlError naming `what` when glGetError reports an error (and drains the queue).
void check_gl(const char* what);

}  // namespace bsc::engine
