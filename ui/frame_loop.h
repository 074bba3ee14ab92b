#pragma once
// Drives the viewer frame by frame on a surface (a GLFW window or a headless render
// target): the interactive loop with its test script, the headless screenshot and the
// frame-time benchmark.
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

#include "image.h"
#include "imgui_layer.h"
#include "script.h"
#include "viewer.h"

namespace bsc::viewer {

// Where frames are drawn and shown.
class FrameSurface {
 public:
  virtual ~FrameSurface() = default;
  virtual glm::ivec2 size() const = 0;  // framebuffer pixels
  virtual bool closed() const = 0;      // the user closed the window
  virtual void begin_frame() = 0;       // poll events, bind the framebuffer
  virtual void end_frame() = 0;         // present (swap) or finish
  virtual engine::Image capture() = 0;  // the frame just drawn (before end_frame)
};

struct LoopOptions {
  bool ui = true;
  int frames_to_run = 0;  // 0: until closed or the script quits
};

// Renders one frame: update, panels, scene, UI. `ui` may be null (no panels).
void render_frame(Viewer& viewer, FrameSurface& surface, ImGuiLayer* ui, double dt);

// Interactive loop (window) or scripted loop (window or headless). Returns the exit code.
int run_loop(Viewer& viewer, FrameSurface& surface, ImGuiLayer* ui, ScriptRunner& script,
             const LoopOptions& options);

// Median and 99th percentile of frame times in milliseconds.
struct FrameTimes {
  double median_ms = 0;
  double p99_ms = 0;
  double cpu_ms_per_frame = 0;  // process CPU time (all threads) per frame, when measured
};
FrameTimes summarize_frame_times(std::vector<double> ms);

// Renders `frames` frames, scrubbing through the sequence one frame per render; with
// `while_running` the pipeline is re-run whenever it goes idle, so it works throughout.
FrameTimes bench_frames(Viewer& viewer, FrameSurface& surface, ImGuiLayer* ui, int frames,
                        bool while_running);

// Writes `image` as a PNG (atomically). Throws InputError when the path is unwritable.
void write_png(const std::string& path, const engine::Image& image);

}  // namespace bsc::viewer
