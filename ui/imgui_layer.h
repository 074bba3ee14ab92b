#pragma once
// Dear ImGui set up for the viewer: with the GLFW back end in a window, or fed by hand
// (display size, time step) in a headless context. Rendering uses ImGui's OpenGL3 back end
// compiled into the project on glad, since the copy in libimgui.a has its own GL loader
// that fails on OSMesa.
#include <array>

struct GLFWwindow;

namespace bsc::viewer {

// ImGui draws its windows without a background: the viewer has the engine fill the window
// rectangles in this colour instead (Renderer::draw_screen_rects), because ImGui's textured
// fills cost a software rasteriser several milliseconds a frame.
constexpr std::array<float, 4> kPanelBackground = {0.065f, 0.068f, 0.08f, 0.94f};

class ImGuiLayer {
 public:
  // `window` null: headless. Needs the GL context current. Never writes imgui.ini.
  explicit ImGuiLayer(GLFWwindow* window);
  ~ImGuiLayer();
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  // Starts a UI frame. Headless: of the given size in pixels and time step in seconds.
  void begin_frame(int width, int height, double dt);
  // Draws the UI built since begin_frame into the bound framebuffer.
  void end_frame();

 private:
  bool windowed_ = false;
};

}  // namespace bsc::viewer
