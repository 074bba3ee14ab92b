#include "window.h"

#include <GLFW/glfw3.h>

#include <mutex>

#include "gl_loader.h"

namespace bsc::engine {
namespace {

std::string& last_glfw_error() {
  static std::string message;
  return message;
}

void record_glfw_error(int /*code*/, const char* description) {
  last_glfw_error() = description ? description : "unknown GLFW error";
}

// GLFW is initialised once per process and stays up: terminating and re-initialising it
// around every window is slow and buys nothing.
void init_glfw() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] {
    glfwSetErrorCallback(record_glfw_error);
    ok = glfwInit() == GLFW_TRUE;
  });
  if (!ok) throw GlError("cannot open a window: " + last_glfw_error());
}

}  // namespace

Window::Window(const WindowOptions& options) {
  init_glfw();
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SAMPLES, options.samples);
  window_ =
      glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (!window_) throw GlError("cannot open a 3.3 core OpenGL window: " + last_glfw_error());
  glfwMakeContextCurrent(window_);
  try {
    load_gl(reinterpret_cast<GlProcLoader>(glfwGetProcAddress));
  } catch (...) {
    glfwDestroyWindow(window_);
    throw;
  }
  glfwSwapInterval(options.vsync ? 1 : 0);
  glfwSetWindowUserPointer(window_, this);
  glfwSetDropCallback(window_, [](GLFWwindow* w, int count, const char** paths) {
    auto* self = static_cast<Window*>(glfwGetWindowUserPointer(w));
    if (!self || !self->drop_) return;
    self->drop_(std::vector<std::string>(paths, paths + count));
  });
}

Window::~Window() {
  if (window_) glfwDestroyWindow(window_);
}

bool Window::should_close() const { return glfwWindowShouldClose(window_); }
void Window::request_close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void Window::swap_buffers() { glfwSwapBuffers(window_); }
void Window::poll_events() { glfwPollEvents(); }

std::pair<int, int> Window::framebuffer_size() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return {w, h};
}

std::pair<int, int> Window::window_size() const {
  int w = 0, h = 0;
  glfwGetWindowSize(window_, &w, &h);
  return {w, h};
}

void Window::set_title(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }

void Window::on_drop(std::function<void(const std::vector<std::string>&)> callback) {
  drop_ = std::move(callback);
}

}  // namespace bsc::engine
