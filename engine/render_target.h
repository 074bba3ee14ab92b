#pragma once
// An off-screen framebuffer (colour + depth), optionally multisampled, that can be read
// back into an Image. Headless contexts draw only into these.
#include "gl_objects.h"
#include "image.h"

namespace bsc::engine {

class RenderTarget {
 public:
  // Throws GlError when the framebuffer is incomplete (size too large...). Leaves the
  // current framebuffer binding alone.
  RenderTarget(int width, int height, int samples = 0);
  int width() const { return width_; }
  int height() const { return height_; }
  GLuint framebuffer() const { return framebuffer_.id(); }
  // Binds for drawing and sets the viewport to the whole target.
  void bind() const;
  // The pixels drawn so far (resolving multisampling first). Leaves this target bound.
  Image read() const;

 private:
  int width_, height_, samples_;
  GlObject framebuffer_{GlObjectKind::Framebuffer};
  GlObject color_{GlObjectKind::Renderbuffer};
  GlObject depth_{GlObjectKind::Renderbuffer};
  GlObject resolve_framebuffer_, resolve_color_;  // when multisampled
};

}  // namespace bsc::engine
