#pragma once
// Dear ImGui set up for the viewer: with the GLFW back end in a window, or fed by hand
// (display size, time step) in a headless context. Rendering uses ImGui's OpenGL3 back end
// compiled into the project on glad, since the copy in libimgui.a has its own GL loader
// that fails on OSMesa.
struct GLFWwindow;

namespace bsc::viewer {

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
