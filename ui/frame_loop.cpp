#include "frame_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>

#include "atomic_file.h"
#include "gl.h"

namespace bsc::viewer {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// CPU time of the whole process (every thread, the rasteriser's too), in ms.
double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

}  // namespace

void render_frame(Viewer& viewer, FrameSurface& surface, ImGuiLayer* ui, double dt) {
  const glm::ivec2 size = surface.size();
  viewer.update(dt);
  if (ui) {
    ui->begin_frame(size.x, size.y, dt);
    viewer.draw_panels(size);
  }
  viewer.render_scene(size);
  if (ui) ui->end_frame();
}

int run_loop(Viewer& viewer, FrameSurface& surface, ImGuiLayer* ui, ScriptRunner& script,
             const LoopOptions& options) {
  auto last = Clock::now();
  for (int frame = 0; !surface.closed(); ++frame) {
    if (options.frames_to_run > 0 && frame >= options.frames_to_run) {
      std::cout << "ran " << frame << " frames" << std::endl;
      return 0;
    }
    if (!script.empty()) {
      const auto step = script.step(viewer);
      if (step == ScriptRunner::Step::Quit) return 0;
      if (step == ScriptRunner::Step::Failed) return 1;
    }
    surface.begin_frame();
    const auto now = Clock::now();
    const double dt = std::clamp(seconds_between(last, now), 1e-4, 0.25);
    last = now;
    render_frame(viewer, surface, ui, dt);
    if (auto path = script.take_screenshot_request()) {
      write_png(*path, surface.capture());
      std::cout << "script: wrote " << *path << std::endl;
    }
    surface.end_frame();
  }
  return 0;
}

FrameTimes summarize_frame_times(std::vector<double> ms) {
  FrameTimes t;
  if (ms.empty()) return t;
  std::sort(ms.begin(), ms.end());
  const size_t n = ms.size();
  t.median_ms = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  // Nearest rank: the smallest value with at least 99% of the samples at or below it.
  const size_t rank = static_cast<size_t>(std::ceil(0.99 * static_cast<double>(n)));
  t.p99_ms = ms[std::clamp<size_t>(rank, 1, n) - 1];
  return t;
}

FrameTimes bench_frames(Viewer& viewer, FrameSurface& surface, ImGuiLayer* ui, int frames,
                        bool while_running) {
  std::vector<double> times;
  times.reserve(frames);
  const int count = std::max(viewer.frame_count(), 1);
  const int start = viewer.playback().frame;
  double dt = 1.0 / 60.0;
  constexpr int kWarmUp = 5;
  double cpu_start = 0;
  for (int i = -kWarmUp; i < frames && !surface.closed(); ++i) {
    if (i == 0) cpu_start = process_cpu_ms();
    if (while_running && !viewer.worker().status().active()) viewer.run_pipeline();
    viewer.set_frame((start + std::max(i, 0)) % count);
    const auto t0 = Clock::now();
    surface.begin_frame();
    render_frame(viewer, surface, ui, dt);
    surface.end_frame();  // includes glFinish (headless) or the swap (window)
    const auto t1 = Clock::now();
    dt = seconds_between(t0, t1);
    if (i >= 0) times.push_back(1000.0 * dt);
  }
  const double cpu = process_cpu_ms() - cpu_start;
  FrameTimes t = summarize_frame_times(std::move(times));
  t.cpu_ms_per_frame = cpu / std::max(frames, 1);
  return t;
}

void write_png(const std::string& path, const engine::Image& image) {
  const std::string png = engine::encode_png(image);
  write_file_atomically(
      path,
      [&](std::ostream& out) { out.write(png.data(), static_cast<std::streamsize>(png.size())); },
      true);
}

}  // namespace bsc::viewer
