#pragma once
// The two FrameSurfaces: a GLFW window and a headless render target.
#include <memory>

#include "frame_loop.h"
#include "headless_context.h"
#include "render_target.h"
#include "window.h"

namespace bsc::viewer {

class WindowSurface final : public FrameSurface {
 public:
  explicit WindowSurface(engine::Window& window) : window_(window) {}
  glm::ivec2 size() const override;
  bool closed() const override { return window_.should_close(); }
  void begin_frame() override;
  void end_frame() override { window_.swap_buffers(); }
  engine::Image capture() override;

 private:
  engine::Window& window_;
};

class HeadlessSurface final : public FrameSurface {
 public:
  HeadlessSurface(int width, int height, int samples) : target_(width, height, samples) {}
  glm::ivec2 size() const override { return {target_.width(), target_.height()}; }
  bool closed() const override { return false; }
  void begin_frame() override { target_.bind(); }
  void end_frame() override;
  engine::Image capture() override { return target_.read(); }

 private:
  engine::RenderTarget target_;
};

}  // namespace bsc::viewer
