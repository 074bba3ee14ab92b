#pragma once
// OpenGL 3.3 core contexts without a window (tests, screenshots, benchmarks). There is no
// default framebuffer to draw into: render into a RenderTarget (render_target.h).
#include <memory>
#include <string>

namespace bsc::engine {

enum class HeadlessApi {
  Auto,    // EGL surfaceless, else OSMesa
  Egl,     // EGL_PLATFORM_SURFACELESS_MESA: no display server needed
  OSMesa,  // Mesa's off-screen library, the fallback
};

// "auto", "egl", "osmesa" (throws std::invalid_argument on anything else).
HeadlessApi parse_headless_api(const std::string& name);

class HeadlessContext {
 public:
  virtual ~HeadlessContext() = default;
  virtual const char* api_name() const = 0;
  // Makes the context current on the calling thread and loads its GL entry points.
  virtual void make_current() = 0;
};

// Creates a context and makes it current. Throws GlError saying what failed (for Auto:
// why EGL failed and why OSMesa failed).
std::unique_ptr<HeadlessContext> create_headless_context(HeadlessApi api = HeadlessApi::Auto);

// The back ends, for create_headless_context (each throws GlError when unavailable).
std::unique_ptr<HeadlessContext> create_egl_context();
std::unique_ptr<HeadlessContext> create_osmesa_context();

}  // namespace bsc::engine
