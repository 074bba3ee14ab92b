#include "surfaces.h"

#include "gl.h"

namespace bsc::viewer {

glm::ivec2 WindowSurface::size() const {
  const auto [w, h] = window_.framebuffer_size();
  return {std::max(w, 1), std::max(h, 1)};
}

void WindowSurface::begin_frame() {
  engine::Window::poll_events();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  const glm::ivec2 s = size();
  glViewport(0, 0, s.x, s.y);
}

engine::Image WindowSurface::capture() {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  const glm::ivec2 s = size();
  return engine::read_pixels(s.x, s.y);
}

void HeadlessSurface::end_frame() { glFinish(); }

}  // namespace bsc::viewer
