#include "viewer.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <stdexcept>

#include "errors.h"
#include "mesh_io.h"
#include "scene_data.h"
#include "sequence.h"

namespace bsc::viewer {
namespace {

const glm::vec3 kTargetColor{0.60f, 0.70f, 0.84f};
const glm::vec3 kPreviewColor{0.86f, 0.74f, 0.62f};
const glm::vec4 kOverlayWire{1.0f, 0.55f, 0.2f, 0.5f};
const glm::vec3 kUnmapped{0.35f, 0.35f, 0.38f};
const glm::vec3 kSourceBasePoint{0.95f, 0.25f, 0.75f};
const glm::vec3 kTargetBasePoint{0.3f, 0.95f, 0.45f};

// A round grid step giving about `lines` lines over `extent`.
float grid_step(float extent, int lines) {
  const float raw = extent / static_cast<float>(lines);
  const float decade = std::pow(10.0f, std::floor(std::log10(std::max(raw, 1e-6f))));
  for (float m : {1.0f, 2.0f, 5.0f})
    if (raw <= m * decade) return m * decade;
  return 10.0f * decade;
}

std::vector<engine::LineVertex> ground_grid(const engine::Bounds& bounds) {
  std::vector<engine::LineVertex> lines;
  const float half = std::max(bounds.radius(), 1e-3f) * 1.6f;
  const float step = grid_step(2.0f * half, 16);
  const glm::vec3 c = bounds.center();
  const float x0 = std::floor((c.x - half) / step) * step,
              z0 = std::floor((c.z - half) / step) * step;
  const int n = static_cast<int>(std::ceil(2.0f * half / step)) + 1;
  const float y = bounds.min.y;
  const glm::vec4 color{1.0f, 1.0f, 1.0f, 0.07f};
  for (int i = 0; i <= n; ++i) {
    const float x = x0 + i * step, z = z0 + i * step;
    lines.push_back({{x, y, z0}, color});
    lines.push_back({{x, y, z0 + n * step}, color});
    lines.push_back({{x0, y, z}, color});
    lines.push_back({{x0 + n * step, y, z}, color});
  }
  return lines;
}

glm::vec3 to_glm(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

DisplayMode parse_display_mode(const std::string& name) {
  if (name == "target") return DisplayMode::Target;
  if (name == "skinned") return DisplayMode::Skinned;
  if (name == "side") return DisplayMode::SideBySide;
  if (name == "overlay") return DisplayMode::Overlay;
  throw std::invalid_argument("unknown display mode '" + name +
                              "' (target, skinned, side, overlay)");
}

struct Viewer::Layout {
  bool target = false;
  bool preview = false;
  bool preview_wire_only = false;
  glm::mat4 preview_model{1.0f};
  engine::Bounds bounds;
};

Viewer::Viewer(ViewerConfig config)
    : config_(std::move(config)),
      request_(config_.request),
      renderer_(std::make_unique<engine::Renderer>()),
      bones_(std::make_unique<engine::BoneTexture>()) {
  settings_.mode = config_.mode;
  playback_.frame = std::clamp(request_.first_frame, 0, std::max(frame_count() - 1, 0));
  source_input_ = request_.source;
  skeleton_input_ = request_.job.source_skeleton_file;
  for (const auto& f : request_.frames) frames_input_ += (frames_input_.empty() ? "" : " ") + f;
  if (request_.frames.size() > 1) {  // show the folder, not every file
    const auto parent = std::filesystem::path(request_.frames.front()).parent_path();
    if (std::all_of(request_.frames.begin(), request_.frames.end(), [&](const std::string& f) {
          return std::filesystem::path(f).parent_path() == parent;
        }))
      frames_input_ = parent.string();
  }
  run_pipeline();
}

Viewer::~Viewer() = default;

void Viewer::run_pipeline() { run_pipeline(request_); }

void Viewer::run_pipeline(RunRequest request) {
  request.first_frame =
      std::clamp(playback_.frame, 0, std::max(static_cast<int>(request.frames.size()) - 1, 0));
  if (request.frames != request_.frames) {
    playback_.frame =
        std::clamp(playback_.frame, 0, std::max(static_cast<int>(request.frames.size()) - 1, 0));
    shown_frame_.reset();
    framed_ = false;
  }
  request_ = std::move(request);
  worker_.start(request_);
}

void Viewer::cancel_pipeline() { worker_.cancel(); }

void Viewer::set_frame(int frame) {
  if (frame_count() == 0) return;
  playback_.frame = std::clamp(frame, 0, frame_count() - 1);
  playback_.clock = 0;
}

void Viewer::open_paths(const std::vector<std::string>& paths) {
  namespace fs = std::filesystem;
  if (paths.empty()) return;
  try {
    RunRequest next = request_;
    std::error_code ec;
    if (paths.size() == 1 && !fs::is_directory(paths[0], ec)) {
      next.source = paths[0];  // one file: a new source for the same frames
      if (next.frames.empty()) next.frames = {paths[0]};
    } else {
      next.frames.clear();
      for (const auto& p : expand_sequence(paths)) next.frames.push_back(p.string());
      if (paths.size() == 1 || next.source.empty()) next.source = next.frames.front();
    }
    message_.clear();
    source_input_ = next.source;
    frames_input_.clear();
    for (const auto& p : paths) frames_input_ += (frames_input_.empty() ? "" : " ") + p;
    run_pipeline(std::move(next));
  } catch (const InputError& e) {
    message_ = e.what();
  }
}

const Skeleton* Viewer::skeleton() const {
  if (source_ && source_->skeleton.size() > 0) return &source_->skeleton;
  if (synthetic_) return &synthetic_->skeleton;
  return nullptr;
}

const SkinWeights* Viewer::weights() const {
  if (source_ && source_->skeleton.size() > 0)
    return source_->weights.num_vertices() == source_->mesh.num_vertices() ? &source_->weights
                                                                           : nullptr;
  if (synthetic_) return &synthetic_->weights;
  return nullptr;
}

void Viewer::update(double dt) {
  sync_source();
  const int count = frame_count();
  if (playback_.playing && count > 0) {
    playback_.clock += dt * request_.job.fps * playback_.speed;
    while (playback_.clock >= 1.0) {
      playback_.clock -= 1.0;
      if (playback_.frame + 1 < count) {
        ++playback_.frame;
      } else if (playback_.loop) {
        playback_.frame = 0;
      } else {
        playback_.playing = false;
        playback_.clock = 0;
      }
    }
  }
  sync_frame();
  update_pose();
  update_colors();
}

void Viewer::sync_source() {
  auto published = worker_.source();
  if (published == source_) return;
  source_ = std::move(published);
  synthetic_.reset();
  selected_joint_ = -1;
  posed_frame_ = -1;
  posed_result_ = nullptr;
  pose_.clear();
  colors_dirty_ = true;
  source_mesh_.reset();
  if (!source_) return;
  const Mesh& mesh = source_->mesh;
  source_mesh_ = std::make_unique<engine::GpuMesh>();
  source_mesh_->set_geometry(flat_positions(mesh.V), flat_triangles(mesh.F));
  if (source_->skeleton.size() == 0 && config_.synthetic_joints > 0 &&
      mesh.num_vertices() >= config_.synthetic_joints)
    synthetic_ = make_synthetic_rig(mesh, config_.synthetic_joints);
  const Skeleton* sk = skeleton();
  const SkinWeights* w = weights();
  if (sk && w && w->num_vertices() == mesh.num_vertices() && w->joints.size() > 0 &&
      w->joints.minCoeff() >= 0 && w->joints.maxCoeff() < sk->size()) {
    std::vector<int32_t> joints;
    std::vector<float> values;
    skin_arrays(*w, joints, values);
    source_mesh_->set_skin(joints, values);
  }
  source_colors_ = position_colors(mesh.V);
  framed_ = false;
}

void Viewer::sync_frame() {
  auto published = worker_.frame(playback_.frame);
  if (!published || !published->ok() || published == shown_frame_) return;
  shown_frame_ = std::move(published);
  if (!target_mesh_) target_mesh_ = std::make_unique<engine::GpuMesh>();
  target_mesh_->set_geometry(flat_positions(shown_frame_->mesh->V),
                             flat_triangles(shown_frame_->mesh->F));
  colors_dirty_ = true;
}

void Viewer::update_pose() {
  skinned_ = false;
  const Skeleton* sk = skeleton();
  if (!sk || !source_mesh_) return;
  const FrameResult* f = shown_frame_.get();
  const bool from_pipeline = f && static_cast<int>(f->global.size()) == sk->size();
  if (!from_pipeline && !synthetic_) return;
  // Recompute only when what the pose comes from changed.
  const void* key = from_pipeline ? static_cast<const void*>(f) : nullptr;
  const int key_frame = from_pipeline ? -1 : playback_.frame;
  if (key != posed_result_ || key_frame != posed_frame_ || pose_.empty()) {
    pose_ = from_pipeline ? f->global
                          : synthetic_pose(*sk, playback_.frame / std::max(request_.job.fps, 1.0));
    posed_result_ = key;
    posed_frame_ = key_frame;
    bones_->set(skinning_matrices(*sk, pose_));
  }
  const SkinWeights* w = weights();
  skinned_ =
      w && source_mesh_->has_skin() && can_skin(*sk, *w, source_mesh_->vertex_count(), pose_);
}

void Viewer::update_colors() {
  if (!colors_dirty_ && settings_.color == uploaded_color_ && settings_.field == uploaded_field_)
    return;
  colors_dirty_ = false;
  uploaded_color_ = settings_.color;
  uploaded_field_ = settings_.field;
  const bool correspondence = settings_.color == ColorMode::Correspondence;
  if (source_mesh_) {
    source_mesh_->set_colors(correspondence ? std::span<const float>(source_colors_)
                                            : std::span<const float>{});
    source_mesh_->set_scalars({});
    if (settings_.color == ColorMode::Field && source_) {
      const auto it = source_->fields.find(settings_.field);
      if (it != source_->fields.end() && it->second.size() == source_mesh_->vertex_count())
        source_mesh_->set_scalars(std::span<const float>(it->second.data(), it->second.size()));
    }
  }
  if (target_mesh_) {
    target_mesh_->set_colors({});
    if (correspondence && shown_frame_ && source_ &&
        static_cast<int>(shown_frame_->map.size()) == source_->mesh.num_vertices())
      target_mesh_->set_colors(transfer_colors(source_colors_, shown_frame_->map,
                                               target_mesh_->vertex_count(), kUnmapped));
  }
}

Viewer::Layout Viewer::layout() const {
  Layout l;
  const bool have_target = shown_frame_ && target_mesh_ && target_mesh_->vertex_count() > 0;
  const bool have_preview = source_mesh_ && source_mesh_->vertex_count() > 0;
  switch (settings_.mode) {
    case DisplayMode::Target:
      l.target = have_target;
      break;
    case DisplayMode::Skinned:
      l.preview = have_preview;
      break;
    case DisplayMode::SideBySide:
      l.target = have_target;
      l.preview = have_preview;
      break;
    case DisplayMode::Overlay:
      l.target = have_target;
      l.preview = have_preview;
      l.preview_wire_only = have_target;
      break;
  }
  const engine::Bounds preview_bounds = posed_preview_bounds();
  if (l.preview && l.target && settings_.mode == DisplayMode::SideBySide) {
    // The preview stands beside the target, across the view it was framed from, and
    // follows the target as it moves.
    const engine::Bounds& t = target_mesh_->bounds();
    const glm::vec3 extent = preview_bounds.max - preview_bounds.min;
    const float separation = 1.15f * std::max(extent.x, extent.z) + 0.1f * extent.y;
    glm::vec3 offset = t.center() - preview_bounds.center() - separation * side_axis_;
    offset.y = 0.0f;
    l.preview_model = glm::translate(glm::mat4(1.0f), offset);
  }
  if (l.target) l.bounds.add(target_mesh_->bounds());
  if (l.preview) l.bounds.add(engine::transformed(preview_bounds, l.preview_model));
  return l;
}

engine::Bounds Viewer::posed_preview_bounds() const {
  if (!source_mesh_) return {};
  engine::Bounds b = source_mesh_->bounds();
  const Skeleton* sk = skeleton();
  if (!skinned_ || !sk || sk->size() == 0) return b;
  // Skinning happens on the GPU: shift the bind bounds by how far the joints moved on average.
  glm::vec3 moved(0.0f);
  for (int j = 0; j < sk->size(); ++j)
    moved +=
        glm::vec3(pose_[j].translation.x(), pose_[j].translation.y(), pose_[j].translation.z()) -
        glm::vec3(sk->joints[j].position.x(), sk->joints[j].position.y(),
                  sk->joints[j].position.z());
  moved /= static_cast<float>(sk->size());
  b.min += moved;
  b.max += moved;
  return b;
}

std::vector<Viewer::Joints> Viewer::visible_joints(const Layout& l) const {
  std::vector<Joints> out;
  const Skeleton* sk = skeleton();
  if (!sk) return out;
  if (l.preview) {
    Joints j;
    j.parents = sk->parents();
    j.positions = skinned_ ? posed_joints(pose_) : points_of(sk->positions());
    for (auto& p : j.positions) p = glm::vec3(l.preview_model * glm::vec4(p, 1.0f));
    out.push_back(std::move(j));
  }
  if (l.target && shown_frame_ && shown_frame_->joints.rows() == sk->size()) {
    Joints j;
    j.parents = sk->parents();
    j.positions = points_of(shown_frame_->joints);
    out.push_back(std::move(j));
  }
  return out;
}

void Viewer::frame_camera(const glm::ivec2& viewport) {
  // Side by side means across this view: the camera's horizontal right direction.
  const glm::vec3 eye_direction = camera_.eye() - camera_.target;
  const glm::vec3 right = glm::cross(glm::vec3(0, 1, 0), eye_direction);
  if (glm::length(right) > 1e-6f) side_axis_ = glm::normalize(right);
  engine::Bounds b = layout().bounds;
  if (b.empty && source_mesh_) b = source_mesh_->bounds();
  if (b.empty) return;
  const glm::vec4 free = free_region(viewport);
  const glm::vec2 size(static_cast<float>(viewport.x), static_cast<float>(std::max(viewport.y, 1)));
  camera_.frame(b.center(), b.radius(), size.x / size.y, glm::vec2(free.z, free.w) / size);
  framed_ = true;
}

glm::vec4 Viewer::free_region(const glm::ivec2& viewport) const {
  const glm::vec2 size(static_cast<float>(viewport.x), static_cast<float>(viewport.y));
  if (!panels_drawn_) return {0.0f, 0.0f, size.x, size.y};
  const float left = std::min(covered_left_, 0.45f * size.x);
  const float right = std::min(covered_right_, 0.3f * size.x);
  const float bottom = std::min(covered_bottom_, 0.4f * size.y);
  return {left, 0.0f, size.x - left - right, size.y - bottom};
}

float Viewer::scene_scale(const Layout& l) const {
  return source_mesh_ ? 2.0f * source_mesh_->bounds().radius() : 2.0f * l.bounds.radius();
}

float Viewer::joint_radius() const {
  return 0.012f * scene_scale(layout()) * settings_.joint_scale;
}

int Viewer::pick_joint(const glm::vec2& pixel, const glm::ivec2& viewport) const {
  const Layout l = layout();
  const auto sets = visible_joints(l);
  std::vector<glm::vec3> centres;
  for (const auto& s : sets) centres.insert(centres.end(), s.positions.begin(), s.positions.end());
  if (centres.empty() || !source_mesh_) return -1;
  const std::vector<float> radii = {1.5f * joint_radius()};  // a little easier to hit than to see
  const int hit = engine::pick_sphere(camera_.ray(pixel, viewport), centres, radii);
  return hit < 0 ? -1 : hit % static_cast<int>(sets.front().positions.size());
}

void Viewer::render_scene(const glm::ivec2& viewport) {
  const Layout l = layout();
  // Centre the picture in the region the panels leave free.
  const glm::vec4 free = free_region(viewport);
  camera_.lens_shift = glm::vec2((free.x + 0.5f * free.z) / viewport.x * 2.0f - 1.0f,
                                 1.0f - (free.y + 0.5f * free.w) / viewport.y * 2.0f);
  if (!framed_ && !l.bounds.empty) frame_camera(viewport);
  const engine::ViewParams view = camera_.view(viewport);
  renderer_->begin_frame(view, engine::Background{});
  if (settings_.grid && !l.bounds.empty) renderer_->draw_lines(ground_grid(l.bounds));
  const float scale = scene_scale(l);

  if (l.target) {
    if (target_mesh_->triangle_count() == 0) {
      engine::PointStyle points;
      points.radius = 0.004f * scale;
      points.color = kTargetColor;
      points.color_source = engine::ColorSource::PerVertex;
      renderer_->draw_points(*target_mesh_, points);
    } else {
      engine::MeshStyle style;
      style.color = kTargetColor;
      style.color_source = engine::ColorSource::PerVertex;
      style.wireframe = settings_.wireframe;
      renderer_->draw_mesh(*target_mesh_, style);
    }
  }
  if (l.preview) {
    engine::MeshStyle style;
    style.model = l.preview_model;
    style.color = kPreviewColor;
    style.color_source = settings_.color == ColorMode::Field ? engine::ColorSource::Scalar
                                                             : engine::ColorSource::PerVertex;
    if (settings_.color == ColorMode::Field && source_) {
      const auto it = source_->fields.find(settings_.field);
      if (it != source_->fields.end()) {
        const auto [lo, hi] = field_range(it->second);
        style.scalar = {settings_.colormap, lo, hi};
      }
    }
    style.bones = skinned_ ? bones_.get() : nullptr;
    style.wireframe = settings_.wireframe || l.preview_wire_only;
    if (l.preview_wire_only) {
      style.surface = false;
      style.wire_color = kOverlayWire;
    }
    renderer_->draw_mesh(*source_mesh_, style);
  }

  // Overlay: skeletons and base points stay visible through the surfaces.
  std::vector<engine::SphereInstance> spheres;
  std::vector<engine::CylinderInstance> cylinders;
  engine::SkeletonStyle skeleton_style;
  skeleton_style.joint_radius = joint_radius();
  skeleton_style.bone_radius = 0.45f * skeleton_style.joint_radius;
  skeleton_style.selected = selected_joint_;
  if (settings_.skeleton)
    for (const auto& j : visible_joints(l))
      engine::append_skeleton(j.positions, j.parents, skeleton_style, spheres, cylinders);
  if (settings_.base_points) {
    const float r = 0.9f * skeleton_style.joint_radius;
    if (l.preview && source_) {
      const SkinWeights* w = weights();
      const Skeleton* sk = skeleton();
      for (int v : source_->base_points) {
        if (v < 0 || v >= source_->mesh.num_vertices()) continue;
        Eigen::Vector3d p = source_->mesh.V.row(v).transpose();
        if (skinned_ && w && sk) p = skin_vertex(p, v, *w, *sk, pose_);
        spheres.push_back(
            {glm::vec3(l.preview_model * glm::vec4(to_glm(p), 1.0f)), r, kSourceBasePoint});
      }
    }
    if (l.target && shown_frame_)
      for (int v : shown_frame_->base_points)
        if (v >= 0 && v < shown_frame_->mesh->num_vertices())
          spheres.push_back(
              {to_glm(shown_frame_->mesh->V.row(v).transpose()), r, kTargetBasePoint});
  }
  if (!spheres.empty() || !cylinders.empty()) {
    renderer_->begin_overlay();
    renderer_->draw_cylinders(cylinders);
    renderer_->draw_spheres(spheres);
  }
  if (panels_drawn_) renderer_->draw_screen_rects(panel_backgrounds_);
  panels_drawn_ = false;
}

}  // namespace bsc::viewer
