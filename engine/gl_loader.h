#pragma once
// Loading the GL entry points and the engine's error type. Free of GL headers, so the
// context back ends (EGL, OSMesa, GLFW) can include it beside their own.
#include <stdexcept>
#include <string>

namespace bsc::engine {

// OpenGL could not do what was asked (no context, a shader that does not compile...).
class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using GlProc = void (*)();
using GlProcLoader = GlProc (*)(const char* name);

// Loads the entry points of the current context through `loader` and checks it is at least
// OpenGL 3.3 core. Contexts of different kinds (GLFW, EGL, OSMesa) have different entry
// points, so this runs again whenever another kind is made current.
void load_gl(GlProcLoader loader);

struct GlInfo {
  std::string vendor;
  std::string renderer;
  std::string version;
  std::string glsl_version;
};
GlInfo gl_info();

}  // namespace bsc::engine
