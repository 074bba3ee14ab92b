// Headless OpenGL through OSMesa, the fallback when EGL is unavailable. GL entry points
// must come from OSMesaGetProcAddress (other loaders find the wrong library).
#include <GL/osmesa.h>

#include <vector>

#include "gl_loader.h"
#include "headless_context.h"

namespace bsc::engine {

namespace {

class OSMesaContextHolder final : public HeadlessContext {
 public:
  OSMesaContextHolder() {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_STENCIL_BITS,
                              8,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context_) throw GlError("OSMesa: OSMesaCreateContextAttribs (3.3 core) failed");
    make_current();
  }

  ~OSMesaContextHolder() override { OSMesaDestroyContext(context_); }

  const char* api_name() const override { return "OSMesa"; }

  void make_current() override {
    // The context's own framebuffer is unused (drawing goes to FBOs) but must exist.
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kSize, kSize))
      throw GlError("OSMesa: OSMesaMakeCurrent failed");
    load_gl(reinterpret_cast<GlProcLoader>(OSMesaGetProcAddress));
  }

 private:
  static constexpr int kSize = 16;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_ = std::vector<unsigned char>(kSize * kSize * 4);
};

}  // namespace

std::unique_ptr<HeadlessContext> create_osmesa_context() {
  return std::make_unique<OSMesaContextHolder>();
}

}  // namespace bsc::engine
