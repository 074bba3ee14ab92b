// bsc-viewer: the pipeline in a real-time viewer. Exit codes: 0 success, 2 bad input or
// usage, 1 internal or OpenGL failure.
#include <malloc.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <thread>

#include "assets.h"
#include "errors.h"
#include "frame_loop.h"
#include "gl.h"
#include "surfaces.h"
#include "viewer_options.h"

namespace bsc::viewer {
namespace {

// Waits for the pipeline (headless only: nothing to draw meanwhile). Returns the exit code
// for a failed run, or -1.
int wait_for_pipeline(Viewer& viewer) {
  while (!viewer.worker().wait_until_idle(std::chrono::milliseconds(200))) {
  }
  const WorkerStatus status = viewer.worker().status();
  if (status.state == RunState::Failed) {
    std::cerr << "bsc-viewer: " << status.error << '\n';
    return status.input_error ? 2 : 1;
  }
  return -1;
}

void print_bench(const FrameTimes& t) {
  std::printf("median %.1f ms  p99 %.1f ms\n", t.median_ms, t.p99_ms);
  std::fflush(stdout);
  // CPU time per frame does not depend on what else the machine runs: a steadier figure.
  std::fprintf(stderr, "bsc-viewer: %.1f ms of CPU per frame (all threads)\n", t.cpu_ms_per_frame);
}

int run_headless(const ViewerOptions& o, ViewerConfig config, ScriptRunner& script) {
  auto context = engine::create_headless_context(engine::parse_headless_api(o.headless_api));
  const engine::GlInfo info = engine::gl_info();
  std::cerr << "bsc-viewer: headless " << context->api_name() << ", " << info.renderer << '\n';
  HeadlessSurface surface(o.width, o.height, o.samples);
  Viewer viewer(std::move(config));
  std::optional<ImGuiLayer> ui;
  if (!o.no_ui) ui.emplace(nullptr);
  ImGuiLayer* layer = ui ? &*ui : nullptr;

  if (!script.empty()) {
    const int code = run_loop(viewer, surface, layer, script, {!o.no_ui, o.frames_to_run});
    if (code != 0 || (o.screenshot.empty() && o.bench == 0)) return code;
  }
  if (!o.screenshot.empty()) {
    if (const int code = wait_for_pipeline(viewer); code >= 0) return code;
    viewer.set_frame(o.frame);
    // A few frames so panels settle their automatic sizes before the capture.
    auto last = std::chrono::steady_clock::now();
    double dt = 1.0 / 60.0;
    for (int i = 0; i < 4; ++i) {
      surface.begin_frame();
      render_frame(viewer, surface, layer, dt);
      if (i < 3) surface.end_frame();
      const auto now = std::chrono::steady_clock::now();
      dt = std::chrono::duration<double>(now - last).count();  // the stats show real render times
      last = now;
    }
    const engine::Image image = surface.capture();
    surface.end_frame();
    write_png(o.screenshot, image);
    std::cerr << "bsc-viewer: wrote " << o.screenshot << " (" << image.width << "x" << image.height
              << ")\n";
  }
  if (o.bench > 0) {
    if (!o.bench_while_running)
      if (const int code = wait_for_pipeline(viewer); code >= 0) return code;
    print_bench(bench_frames(viewer, surface, layer, o.bench, o.bench_while_running));
  }
  return 0;
}

int run_window(const ViewerOptions& o, ViewerConfig config, ScriptRunner& script) {
  engine::WindowOptions wo;
  wo.width = o.width;
  wo.height = o.height;
  wo.title = "BSC Rig viewer";
  wo.vsync = o.vsync && o.bench == 0;
  wo.samples = o.samples;
  engine::Window window(wo);
  WindowSurface surface(window);
  Viewer viewer(std::move(config));
  window.on_drop([&](const std::vector<std::string>& paths) { viewer.open_paths(paths); });
  std::optional<ImGuiLayer> ui;
  if (!o.no_ui) ui.emplace(window.handle());
  ImGuiLayer* layer = ui ? &*ui : nullptr;
  if (o.bench > 0) {
    if (!o.bench_while_running)
      while (viewer.worker().status().active() && !window.should_close()) {
        surface.begin_frame();  // keep the window responsive while waiting
        render_frame(viewer, surface, layer, 1.0 / 60.0);
        surface.end_frame();
      }
    print_bench(bench_frames(viewer, surface, layer, o.bench, o.bench_while_running));
    return 0;
  }
  return run_loop(viewer, surface, layer, script, {!o.no_ui, o.frames_to_run});
}

}  // namespace
}  // namespace bsc::viewer

int main(int argc, char** argv) {
  using namespace bsc::viewer;
  // Mesa's llvmpipe takes and frees large scratch buffers on every draw; with glibc's
  // default thresholds each free goes back to the kernel and the page faults of taking it
  // again cost more than the drawing (a 20k-triangle draw: 15 ms -> 2 ms). Keep it.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
  ViewerOptions options;
  if (const int code = parse_viewer_options(argc, argv, options); code >= 0) return code;
  try {
    ViewerConfig config;
    config.request = resolve_run_request(options, executable_path(argv[0]).string());
    config.synthetic_joints = options.synthetic_rig;
    config.mode = parse_display_mode(options.mode);
    ScriptRunner script(parse_script(options.script));
    return options.headless ? run_headless(options, std::move(config), script)
                            : run_window(options, std::move(config), script);
  } catch (const bsc::InputError& e) {
    std::cerr << "bsc-viewer: " << e.what() << '\n';
    return 2;
  } catch (const bsc::engine::GlError& e) {
    std::cerr << "bsc-viewer: " << e.what() << (options.headless ? "" : " (try --headless)")
              << '\n';
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "bsc-viewer: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "bsc-viewer: internal error: " << e.what() << '\n';
    return 1;
  }
}
