#include "headless_context.h"

#include <stdexcept>

#include "gl_loader.h"

namespace bsc::engine {

HeadlessApi parse_headless_api(const std::string& name) {
  if (name == "auto") return HeadlessApi::Auto;
  if (name == "egl") return HeadlessApi::Egl;
  if (name == "osmesa") return HeadlessApi::OSMesa;
  throw std::invalid_argument("unknown headless OpenGL API '" + name + "' (auto, egl, osmesa)");
}

std::unique_ptr<HeadlessContext> create_headless_context(HeadlessApi api) {
  switch (api) {
    case HeadlessApi::Egl:
      return create_egl_context();
    case HeadlessApi::OSMesa:
      return create_osmesa_context();
    case HeadlessApi::Auto:
      break;
  }
  std::string egl_problem;
  try {
    return create_egl_context();
  } catch (const GlError& e) {
    egl_problem = e.what();
  }
  try {
    return create_osmesa_context();
  } catch (const GlError& e) {
    throw GlError("no headless OpenGL 3.3 context: " + egl_problem + "; " + e.what());
  }
}

}  // namespace bsc::engine
