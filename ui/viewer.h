#pragma once
// The viewer's state and its frame: pulls published pipeline results, uploads what
// changed, draws the scene through the engine and the panels through ImGui. Runs on the
// UI thread with the GL context current; never waits on the pipeline.
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera.h"
#include "pipeline_worker.h"
#include "renderer.h"
#include "rig_exporter.h"
#include "synthetic_rig.h"

namespace bsc::viewer {

enum class DisplayMode { Target, Skinned, SideBySide, Overlay };
enum class ColorMode { Plain, Correspondence, Field };
DisplayMode parse_display_mode(const std::string& name);  // target | skinned | side | overlay

struct ViewSettings {
  DisplayMode mode = DisplayMode::SideBySide;
  ColorMode color = ColorMode::Plain;
  std::string field;  // SourceResult::fields key shown in ColorMode::Field
  engine::Colormap colormap = engine::Colormap::Viridis;
  bool skeleton = true;
  bool base_points = true;
  bool wireframe = false;
  bool grid = true;
  float joint_scale = 1.0f;
};

struct Playback {
  int frame = 0;
  bool playing = false;
  float speed = 1.0f;
  bool loop = true;
  double clock = 0;  // fractional frames accumulated while playing
};

struct ViewerConfig {
  RunRequest request;
  int synthetic_joints = 0;  // stand-in rig when the source has no skeleton (0: none)
  DisplayMode mode = DisplayMode::SideBySide;
};

class Viewer {
 public:
  // Needs the GL context current (builds the renderer). Starts the pipeline.
  explicit Viewer(ViewerConfig config);
  ~Viewer();

  // One frame: takes what the pipeline published, advances playback, uploads changes.
  void update(double dt);
  // ImGui panels (between ImGuiLayer::begin_frame and end_frame); also handles mouse and
  // keys on the 3D view when ImGui does not want them.
  void draw_panels(const glm::ivec2& viewport);
  // Draws the 3D scene into the bound framebuffer.
  void render_scene(const glm::ivec2& viewport);

  // Actions (panels, scripts, drag and drop).
  void run_pipeline();  // with the current request
  void run_pipeline(RunRequest request);
  void cancel_pipeline();
  void set_frame(int frame);
  void open_paths(const std::vector<std::string>& paths);  // dropped files / folders
  void frame_camera(const glm::ivec2& viewport);
  void reframe() { framed_ = false; }  // frame the scene again on the next render (key F)
  int pick_joint(const glm::vec2& pixel, const glm::ivec2& viewport) const;
  // Exports the frames ready now as a rigged glTF in the background (false: not started).
  bool export_rig(const std::string& path);
  const RigExporter& exporter() const { return exporter_; }

  PipelineWorker& worker() { return worker_; }
  const RunRequest& request() const { return request_; }
  ViewSettings& settings() { return settings_; }
  Playback& playback() { return playback_; }
  engine::OrbitCamera& camera() { return camera_; }
  int selected_joint() const { return selected_joint_; }
  void select_joint(int joint) { selected_joint_ = joint; }
  int frame_count() const { return static_cast<int>(request_.frames.size()); }
  // The frame result drawn now (may lag the playback frame until it is ready).
  const FrameResult* shown_frame() const { return shown_frame_.get(); }
  const SourceResult* shown_source() const { return source_.get(); }
  const std::string& message() const { return message_; }

 private:
  struct Layout;
  struct Joints {
    std::vector<glm::vec3> positions;  // world, after the item's offset
    std::vector<int> parents;
  };
  void sync_source();
  void sync_frame();
  void update_colors();
  void update_pose();
  Layout layout() const;
  engine::Bounds posed_preview_bounds() const;
  float scene_scale(const Layout& layout) const;  // the source's size (world units)
  float joint_radius() const;
  // Pixels of the viewport not under panels: x, y (top left), width, height.
  glm::vec4 free_region(const glm::ivec2& viewport) const;
  std::vector<Joints> visible_joints(const Layout& layout) const;
  const Skeleton* skeleton() const;
  const SkinWeights* weights() const;
  void draw_load_panel();
  void draw_pipeline_panel();
  void draw_view_panel();
  void draw_export_panel();
  void draw_stats_panel();
  void draw_timeline(const glm::ivec2& viewport);
  void handle_view_input(const glm::ivec2& viewport);

  ViewerConfig config_;
  RunRequest request_;
  PipelineWorker worker_;
  std::unique_ptr<engine::Renderer> renderer_;
  std::unique_ptr<engine::GpuMesh> source_mesh_, target_mesh_;
  std::unique_ptr<engine::BoneTexture> bones_;
  engine::OrbitCamera camera_;
  ViewSettings settings_;
  Playback playback_;

  // What is uploaded (compared by identity with what the worker publishes).
  std::shared_ptr<const SourceResult> source_;
  std::shared_ptr<const FrameResult> shown_frame_;
  std::optional<SyntheticRig> synthetic_;
  std::vector<float> source_colors_;
  std::vector<RigidTransform> pose_;  // global transforms drawn on the skinned preview
  bool skinned_ = false;              // the preview is skinned (a rig and a pose fit)
  ColorMode uploaded_color_ = ColorMode::Plain;
  std::string uploaded_field_;
  bool colors_dirty_ = true;  // data changed: upload colours again
  int posed_frame_ = -1;
  const void* posed_result_ = nullptr;
  bool framed_ = false;
  glm::vec3 side_axis_{1.0f, 0.0f, 0.0f};  // side by side: preview at -axis of the target
  bool panels_drawn_ = false;              // this frame has panels: keep the scene clear of them
  // Framebuffer pixels the panels cover along each edge, measured from their windows.
  float covered_left_ = 0.0f, covered_right_ = 0.0f, covered_bottom_ = 0.0f;
  std::vector<engine::ScreenRect> panel_backgrounds_;  // drawn by the engine under ImGui
  int selected_joint_ = -1;
  RigExporter exporter_;
  std::string export_path_ = "out/viewer/rig.glb";
  bool export_refine_ = true;
  std::string message_;  // last problem shown in the Load panel

  // Panel state.
  std::string source_input_, frames_input_, skeleton_input_;
  std::deque<float> frame_times_ms_;
  std::string quality_key_;
  glm::vec2 press_position_{0.0f};
  bool dragging_ = false;
};

}  // namespace bsc::viewer
