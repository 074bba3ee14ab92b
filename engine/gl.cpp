#include "gl.h"

#include <cstdio>

namespace bsc::engine {
namespace {

std::string gl_string(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return s ? s : "";
}

}  // namespace

void load_gl(GlProcLoader loader) {
  const int version = gladLoadGL(loader);
  if (version == 0) throw GlError("could not load the OpenGL entry points");
  const int major = GLAD_VERSION_MAJOR(version), minor = GLAD_VERSION_MINOR(version);
  if (major < 3 || (major == 3 && minor < 3))
    throw GlError("OpenGL 3.3 core is required, the context offers " + std::to_string(major) + "." +
                  std::to_string(minor));
}

GlInfo gl_info() {
  return {gl_string(GL_VENDOR), gl_string(GL_RENDERER), gl_string(GL_VERSION),
          gl_string(GL_SHADING_LANGUAGE_VERSION)};
}

void check_gl(const char* what) {
  GLenum first = glGetError();
  if (first == GL_NO_ERROR) return;
  for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; ++i) {
  }
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", first);
  throw GlError(std::string("OpenGL error ") + code + " in " + what);
}

}  // namespace bsc::engine
