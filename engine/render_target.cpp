#include "render_target.h"

#include <string>

namespace bsc::engine {
namespace {

void check_complete(const char* what) {
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw GlError(std::string(what) + " is incomplete (status " + std::to_string(status) + ")");
}

void storage(const GlObject& renderbuffer, int samples, GLenum format, int width, int height) {
  glBindRenderbuffer(GL_RENDERBUFFER, renderbuffer.id());
  if (samples > 0)
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
  else
    glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
}

}  // namespace

RenderTarget::RenderTarget(int width, int height, int samples)
    : width_(width), height_(height), samples_(samples) {
  if (width <= 0 || height <= 0) throw GlError("a render target needs a positive size");
  GLint previous = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previous);
  storage(color_, samples, GL_RGBA8, width, height);
  storage(depth_, samples, GL_DEPTH24_STENCIL8, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.id());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_.id());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                            depth_.id());
  check_complete("the render target");
  if (samples > 0) {
    resolve_framebuffer_ = GlObject(GlObjectKind::Framebuffer);
    resolve_color_ = GlObject(GlObjectKind::Renderbuffer);
    storage(resolve_color_, 0, GL_RGBA8, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_framebuffer_.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              resolve_color_.id());
    check_complete("the resolve target");
  }
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous));
  check_gl("creating a render target");
}

void RenderTarget::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.id());
  glViewport(0, 0, width_, height_);
}

Image RenderTarget::read() const {
  if (samples_ > 0) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_framebuffer_.id());
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_framebuffer_.id());
  } else {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_.id());
  }
  Image image = read_pixels(width_, height_);
  bind();
  return image;
}

}  // namespace bsc::engine
