// Headless OpenGL through EGL on Mesa's surfaceless platform: no X server, no device
// files needed (llvmpipe renders in software).
#define EGL_NO_X11  // the surfaceless platform needs no X11 types
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "gl_loader.h"
#include "headless_context.h"

namespace bsc::engine {
namespace {

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string egl_error(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", eglGetError());
  return std::string("EGL: ") + what + " failed (" + code + ")";
}

class EglContext final : public HeadlessContext {
 public:
  EglContext() {
    const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!has_extension(client_extensions, "EGL_MESA_platform_surfaceless"))
      throw GlError("EGL: the surfaceless platform (EGL_MESA_platform_surfaceless) is missing");
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display) throw GlError("EGL: eglGetPlatformDisplayEXT is missing");
    display_ = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY) throw GlError(egl_error("eglGetPlatformDisplayEXT"));
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) throw GlError(egl_error("eglInitialize"));
    initialized_ = true;
    if (!has_extension(eglQueryString(display_, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context"))
      throw GlError("EGL: surfaceless contexts (EGL_KHR_surfaceless_context) are missing");
    if (!eglBindAPI(EGL_OPENGL_API)) throw GlError(egl_error("eglBindAPI(EGL_OPENGL_API)"));

    const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(display_, config_attributes, &config, 1, &count) || count < 1)
      config = nullptr;  // EGL_KHR_no_config_context: a context needs no config to draw into FBOs
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         3,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         3,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attributes);
    if (context_ == EGL_NO_CONTEXT) throw GlError(egl_error("eglCreateContext (3.3 core)"));
    make_current();
  }

  ~EglContext() override {
    if (context_ != EGL_NO_CONTEXT) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display_, context_);
    }
    if (initialized_) eglTerminate(display_);
  }

  const char* api_name() const override { return "EGL"; }

  void make_current() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw GlError(egl_error("eglMakeCurrent"));
    load_gl(reinterpret_cast<GlProcLoader>(eglGetProcAddress));
  }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  bool initialized_ = false;
};

}  // namespace

std::unique_ptr<HeadlessContext> create_egl_context() { return std::make_unique<EglContext>(); }

}  // namespace bsc::engine
