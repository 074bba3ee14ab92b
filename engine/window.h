#pragma once
// A GLFW window with an OpenGL 3.3 core context (GLFW 3.3 is X11 only: it needs a display,
// e.g. `xvfb-run -a` under tests).
#include <functional>
#include <string>
#include <utility>
#include <vector>

struct GLFWwindow;

namespace bsc::engine {

struct WindowOptions {
  int width = 1280;
  int height = 720;
  std::string title = "BSC Rig";
  bool visible = true;
  bool vsync = true;
  int samples = 4;  // multisampling of the default framebuffer (0: off)
};

class Window {
 public:
  // Opens the window and makes its context current; throws GlError when there is no display
  // or no 3.3 core context.
  explicit Window(const WindowOptions& options);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* handle() const { return window_; }
  bool should_close() const;
  void request_close();
  void swap_buffers();
  static void poll_events();
  std::pair<int, int> framebuffer_size() const;
  std::pair<int, int> window_size() const;
  void set_title(const std::string& title);

  // Paths dropped onto the window (files or folders), delivered during poll_events.
  void on_drop(std::function<void(const std::vector<std::string>&)> callback);

 private:
  GLFWwindow* window_ = nullptr;
  std::function<void(const std::vector<std::string>&)> drop_;
};

}  // namespace bsc::engine
