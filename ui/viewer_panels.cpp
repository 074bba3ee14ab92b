// The viewer's Dear ImGui panels: load, pipeline, view, export, stats, timeline; and the
// mouse and keys on the 3D view.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <sstream>

#include "errors.h"
#include "imgui_layer.h"
#include "scene_data.h"
#include "sequence.h"
#include "viewer.h"

namespace bsc::viewer {
namespace {

constexpr float kSideWidth = 340.0f;
constexpr float kStatsWidth = 260.0f;
constexpr float kTimelineHeight = 92.0f;
constexpr float kMargin = 8.0f;

ImU32 state_color(FrameState state) {
  switch (state) {
    case FrameState::Pending:
      return IM_COL32(70, 74, 82, 255);
    case FrameState::Running:
      return IM_COL32(230, 190, 60, 255);
    case FrameState::Ready:
      return IM_COL32(70, 190, 110, 255);
    case FrameState::Failed:
      return IM_COL32(220, 70, 60, 255);
  }
  return IM_COL32(0, 0, 0, 255);
}

std::vector<std::string> split_arguments(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string word; in >> word;) out.push_back(word);
  return out;
}

void help_marker(const char* text) {
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

void colormap_legend(engine::Colormap map, float lo, float hi) {
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x, height = 12.0f;
  ImDrawList* draw = ImGui::GetWindowDrawList();
  constexpr int kSteps = 32;
  for (int i = 0; i < kSteps; ++i) {
    const glm::vec3 a = engine::sample_colormap(map, static_cast<float>(i) / kSteps);
    const glm::vec3 b = engine::sample_colormap(map, static_cast<float>(i + 1) / kSteps);
    const ImU32 ca = ImGui::ColorConvertFloat4ToU32(ImVec4(a.r, a.g, a.b, 1));
    const ImU32 cb = ImGui::ColorConvertFloat4ToU32(ImVec4(b.r, b.g, b.b, 1));
    const float x0 = origin.x + width * i / kSteps, x1 = origin.x + width * (i + 1) / kSteps;
    draw->AddRectFilledMultiColor(ImVec2(x0, origin.y), ImVec2(x1, origin.y + height), ca, cb, cb,
                                  ca);
  }
  ImGui::Dummy(ImVec2(width, height));
  ImGui::Text("%.4g", lo);
  ImGui::SameLine(std::max(width - 60.0f, 60.0f));
  ImGui::Text("%.4g", hi);
}

}  // namespace

void Viewer::draw_panels(const glm::ivec2& viewport) {
  const ImGuiIO& io = ImGui::GetIO();
  const float width = io.DisplaySize.x, height = io.DisplaySize.y;
  panels_drawn_ = true;
  covered_left_ = covered_right_ = covered_bottom_ = 0.0f;
  // What a window docked at an edge covers, so the scene is framed in the rest.
  panel_backgrounds_.clear();
  auto measure = [&] {
    if (ImGui::IsWindowCollapsed()) return;
    const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    const ImVec2 scale = io.DisplayFramebufferScale;
    panel_backgrounds_.push_back(
        {{pos.x * scale.x, pos.y * scale.y},
         {(pos.x + size.x) * scale.x, (pos.y + size.y) * scale.y},
         {kPanelBackground[0], kPanelBackground[1], kPanelBackground[2], kPanelBackground[3]}});
    if (pos.x < width / 3.0f)
      covered_left_ =
          std::max(covered_left_, (pos.x + size.x + kMargin) * io.DisplayFramebufferScale.x);
    if (pos.x + size.x > 2.0f * width / 3.0f && pos.y < height / 2.0f)
      covered_right_ =
          std::max(covered_right_, (width - pos.x + kMargin) * io.DisplayFramebufferScale.x);
  };
  ImGui::SetNextWindowPos(ImVec2(kMargin, kMargin), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(kSideWidth, height - kTimelineHeight - 3 * kMargin),
                           ImGuiCond_FirstUseEver);
  if (ImGui::Begin("BSC Rig")) {
    measure();
    if (ImGui::CollapsingHeader("Load", ImGuiTreeNodeFlags_DefaultOpen)) draw_load_panel();
    if (ImGui::CollapsingHeader("Pipeline", ImGuiTreeNodeFlags_DefaultOpen)) draw_pipeline_panel();
    if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) draw_view_panel();
    if (ImGui::CollapsingHeader("Export", ImGuiTreeNodeFlags_DefaultOpen)) draw_export_panel();
  }
  ImGui::End();
  ImGui::SetNextWindowPos(ImVec2(width - kStatsWidth - kMargin, kMargin), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSizeConstraints(ImVec2(kStatsWidth, 0.0f), ImVec2(kStatsWidth, 1e4f));
  // Small windows start with the statistics folded away to leave room for the scene.
  ImGui::SetNextWindowCollapsed(width < 1100.0f, ImGuiCond_FirstUseEver);
  if (ImGui::Begin("Stats", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    measure();
    draw_stats_panel();
  }
  ImGui::End();
  draw_timeline(viewport);
  covered_bottom_ = (kTimelineHeight + 2 * kMargin) * io.DisplayFramebufferScale.y;
  handle_view_input(viewport);
}

void Viewer::draw_load_panel() {
  ImGui::PushItemWidth(-70.0f);
  ImGui::InputText("source", &source_input_);
  ImGui::InputText("frames", &frames_input_);
  help_marker("A folder, a glob such as poses/*.obj, or files separated by spaces.");
  ImGui::PopItemWidth();
  if (ImGui::Button("Open and run")) {
    try {
      RunRequest next = request_;
      next.frames.clear();
      for (const auto& p : expand_sequence(split_arguments(frames_input_)))
        next.frames.push_back(p.string());
      next.source = source_input_.empty() ? next.frames.front() : source_input_;
      source_input_ = next.source;
      message_.clear();
      run_pipeline(std::move(next));
    } catch (const InputError& e) {
      message_ = e.what();
    }
  }
  ImGui::SameLine();
  ImGui::TextDisabled("or drop files or a folder here");
  if (!message_.empty())
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", message_.c_str());
  ImGui::TextDisabled("%d frames", frame_count());
}

void Viewer::draw_pipeline_panel() {
  const WorkerStatus status = worker_.status();
  bool rerun = false;
  if (ImGui::Button("Run")) run_pipeline();
  ImGui::SameLine();
  ImGui::BeginDisabled(!status.active());
  if (ImGui::Button("Cancel")) cancel_pipeline();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::Text("%s%s, %d worker%s", to_string(status.state),
              status.source_reused ? " (source reused)" : "", status.threads,
              status.threads == 1 ? "" : "s");
  ImGui::TextDisabled("Source options (re-run everything)");
  ImGui::PushItemWidth(-130.0f);
  if (ImGui::InputText("skeleton file", &skeleton_input_, ImGuiInputTextFlags_EnterReturnsTrue)) {
    request_.job.source_skeleton_file = skeleton_input_;
    rerun = true;
  }
  ImGui::PopItemWidth();
  help_marker("A skeleton file instead of extraction; Enter applies.");
  rerun |= ImGui::Checkbox("repair faces", &request_.job.load.repair);
  ImGui::SameLine();
  rerun |= ImGui::Checkbox("largest component", &request_.job.load.keep_largest_component);
  ImGui::SetNextItemWidth(90.0f);
  int match_vertices = request_.job.matching_vertices;
  if (ImGui::InputInt("match vertices", &match_vertices, 0, 0,
                      ImGuiInputTextFlags_EnterReturnsTrue)) {
    // 0 (off) or a copy fine enough to keep the hands and feet.
    request_.job.matching_vertices =
        match_vertices <= 0 ? 0 : std::max(match_vertices, JobOptions::kMinMatchingVertices);
    rerun = true;
  }
  help_marker(
      "Meshes with more vertices are matched (and shown) as decimated copies of about this "
      "many; the exported rig is bound to the full source. 0: full resolution. Enter applies.");
  rerun |= ImGui::Checkbox("cap holes", &request_.job.cap_holes);
  help_marker(
      "A mesh with holes, the source or a frame, is matched with them capped (shown with its "
      "caps; the exported rig is bound to the source's file); off: matched as it is.");
  ImGui::TextDisabled("Frame options (re-run frames only)");
  rerun |= ImGui::Checkbox("point-set targets", &request_.frame_load.allow_point_set);
  ImGui::SameLine();
  rerun |= ImGui::Checkbox("frames as points", &request_.job.frames_as_points);
  help_marker("Point-set targets: frames without faces; as points: every frame's faces dropped.");
  ImGui::SetNextItemWidth(70.0f);
  ImGui::SliderInt("threads", &request_.job.threads, 0, std::max(1, resolve_thread_count(0)));
  help_marker("Frame workers; 0: every core but one. Applies at the next run.");
  if (rerun) run_pipeline();

  // One bar per source stage, then the frames.
  if (status.stages.empty())
    ImGui::ProgressBar(source_ ? 1.0f : 0.0f, ImVec2(-1, 0),
                       status.source_reused ? "source reused" : "source");
  for (const StageProgress& p : status.stages) {
    const float fraction = p.total > 0 ? static_cast<float>(p.done) / p.total : 0.0f;
    const std::string label =
        p.stage + " " + std::to_string(p.done) + "/" + std::to_string(p.total);
    ImGui::ProgressBar(fraction, ImVec2(-1, 0), label.c_str());
  }
  const float frames_fraction = status.frames_total > 0
                                    ? static_cast<float>(status.frames_ready) / status.frames_total
                                    : 0.0f;
  const std::string frames_label =
      std::to_string(status.frames_ready) + "/" + std::to_string(status.frames_total) + " frames" +
      (status.frames_failed ? ", " + std::to_string(status.frames_failed) + " failed" : "");
  ImGui::ProgressBar(frames_fraction, ImVec2(-1, 0), frames_label.c_str());
  ImGui::Text("source %.0f ms   frames %.0f ms", status.source_ms, status.frames_ms);
  if (!status.error.empty())
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", status.error.c_str());

  if (ImGui::TreeNode("Timings")) {
    if (source_)
      for (const auto& [name, ms] : source_->timings_ms)
        ImGui::Text("source %-14s %8.1f ms", name.c_str(), ms);
    std::map<std::string, std::pair<double, int>> frame_totals;
    std::vector<const FrameResult*> failed;
    for (const auto& f : worker_.frames()) {
      if (!f) continue;
      if (!f->ok()) failed.push_back(f.get());
      for (const auto& [name, ms] : f->timings_ms) {
        frame_totals[name].first += ms;
        ++frame_totals[name].second;
      }
    }
    for (const auto& [name, total] : frame_totals)
      ImGui::Text("frame  %-14s %8.1f ms mean", name.c_str(), total.first / total.second);
    if (frame_totals.empty()) ImGui::TextDisabled("no per-frame stage timings yet");
    for (size_t i = 0; i < failed.size() && i < 5; ++i)
      ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", failed[i]->error.c_str());
    ImGui::TreePop();
  }
  if (source_ && !source_->notes.empty() &&
      ImGui::TreeNode("Notes", "Notes (%zu)", source_->notes.size())) {
    for (const auto& note : source_->notes) ImGui::TextWrapped("%s", note.c_str());
    ImGui::TreePop();
  }
}

void Viewer::draw_view_panel() {
  int mode = static_cast<int>(settings_.mode);
  const char* modes[] = {"target", "skinned source", "side by side", "overlaid"};
  ImGui::SetNextItemWidth(160.0f);
  if (ImGui::Combo("display", &mode, modes, IM_ARRAYSIZE(modes))) {
    settings_.mode = static_cast<DisplayMode>(mode);
    framed_ = false;
  }
  ImGui::SameLine();
  if (ImGui::Button("Frame (F)")) framed_ = false;
  ImGui::Checkbox("skeleton", &settings_.skeleton);
  ImGui::SameLine();
  ImGui::Checkbox("base points", &settings_.base_points);
  ImGui::SameLine();
  ImGui::Checkbox("grid", &settings_.grid);
  ImGui::Checkbox("wireframe", &settings_.wireframe);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110.0f);
  ImGui::SliderFloat("joint size", &settings_.joint_scale, 0.25f, 4.0f, "%.2f");

  std::vector<std::string> fields;
  if (source_)
    for (const auto& [name, values] : source_->fields) fields.push_back(name);
  std::string current = settings_.color == ColorMode::Plain ? "plain"
                        : settings_.color == ColorMode::Correspondence
                            ? "correspondence"
                            : "field: " + settings_.field;
  ImGui::SetNextItemWidth(200.0f);
  if (ImGui::BeginCombo("colour", current.c_str())) {
    if (ImGui::Selectable("plain", settings_.color == ColorMode::Plain))
      settings_.color = ColorMode::Plain;
    if (ImGui::Selectable("correspondence", settings_.color == ColorMode::Correspondence))
      settings_.color = ColorMode::Correspondence;
    for (const auto& f : fields)
      if (ImGui::Selectable(("field: " + f).c_str(),
                            settings_.color == ColorMode::Field && settings_.field == f)) {
        settings_.color = ColorMode::Field;
        settings_.field = f;
      }
    ImGui::EndCombo();
  }
  if (fields.empty()) help_marker("Scalar fields appear here when the pipeline publishes them.");
  if (settings_.color == ColorMode::Correspondence) {
    ImGui::TextWrapped(
        "Colour = position on the source, carried to the target by the map; grey: no source vertex "
        "lands there.");
    if (!shown_frame_ || shown_frame_->map.empty())
      ImGui::TextDisabled("(no correspondence map in this frame yet)");
  }
  if (settings_.color == ColorMode::Field && source_) {
    int map = static_cast<int>(settings_.colormap);
    const char* maps[] = {"viridis", "diverging"};
    ImGui::SetNextItemWidth(120.0f);
    if (ImGui::Combo("colour map", &map, maps, IM_ARRAYSIZE(maps)))
      settings_.colormap = static_cast<engine::Colormap>(map);
    const auto it = source_->fields.find(settings_.field);
    if (it != source_->fields.end()) {
      const auto [lo, hi] = field_range(it->second);
      colormap_legend(settings_.colormap, lo, hi);
    }
  }
  const Skeleton* sk = skeleton();
  if (!sk) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
    ImGui::TextWrapped("No skeleton yet (the pipeline's skeleton stage has not run).");
    ImGui::PopStyleColor();
  } else {
    ImGui::TextWrapped(
        "%d joints%s; %s", sk->size(), synthetic_ ? " (synthetic stand-in)" : "",
        skinned_ ? "preview skinned on the GPU" : "bind pose (no transforms for this frame)");
    if (selected_joint_ >= 0 && selected_joint_ < sk->size()) {
      const Joint& j = sk->joints[selected_joint_];
      ImGui::Text("selected: %s (parent %s)", j.name.c_str(),
                  j.parent >= 0 ? sk->joints[j.parent].name.c_str() : "none");
    } else {
      ImGui::TextDisabled("click a joint to select it");
    }
  }
}

bool Viewer::export_rig(const std::string& path) {
  JobOptions options = request_.job;
  options.refine_rig = export_refine_;
  return exporter_.start(worker_.source(), worker_.frames(), options, path);
}

void Viewer::draw_export_panel() {
  const auto frames = worker_.frames();
  const int ready = static_cast<int>(std::count_if(frames.begin(), frames.end(),
                                                   [](const auto& f) { return f && f->ok(); }));
  const bool has_rig = source_ && source_->skeleton.size() > 0;
  ImGui::PushItemWidth(-70.0f);
  ImGui::InputText("file", &export_path_);
  help_marker(".glb (one file) or .gltf (+ .bin beside it).");
  ImGui::InputDouble("fps", &request_.job.fps, 0, 0, "%.1f");
  request_.job.fps = std::clamp(request_.job.fps, 1.0, 1000.0);
  ImGui::PopItemWidth();
  ImGui::Checkbox("refine against every frame", &export_refine_);
  help_marker("Fit weights and transforms so that skinning the source reproduces the frames (slower).");
  ImGui::BeginDisabled(!has_rig || ready == 0 || exporter_.busy());
  const std::string label = "Export rigged glTF (" + std::to_string(ready) + " frames)";
  if (ImGui::Button(label.c_str())) export_rig(export_path_);
  ImGui::EndDisabled();
  if (exporter_.busy()) {
    ImGui::SameLine();
    if (ImGui::Button("Cancel export")) exporter_.cancel();
  }
  const std::string status = exporter_.status();
  if (!status.empty()) ImGui::TextWrapped("%s", status.c_str());
}

void Viewer::draw_stats_panel() {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::Text("%.1f fps   %.2f ms/frame", io.Framerate, 1000.0f / std::max(io.Framerate, 1e-3f));
  const std::vector<float> times(frame_times_ms_.begin(), frame_times_ms_.end());
  if (!times.empty()) {
    const float worst = *std::max_element(times.begin(), times.end());
    ImGui::PlotLines(
        "##frame times", times.data(), static_cast<int>(times.size()), 0,
        ("frame time, max " + std::to_string(static_cast<int>(std::ceil(worst))) + " ms").c_str(),
        0.0f, std::max(worst, 16.7f), ImVec2(-1, 48));
  }
  if (source_ && source_->holes_capped > 0) {
    const int file_vertices = source_->loaded_mesh->num_vertices();
    if (source_->mesh.num_vertices() == file_vertices + source_->cap_vertices)
      ImGui::Text("source: %d vertices + %d caps", file_vertices, source_->holes_capped);
    else  // capped, then decimated
      ImGui::Text("source: %d + %d caps -> %d", file_vertices, source_->holes_capped,
                  source_->mesh.num_vertices());
  } else if (source_ && source_->loaded_mesh)
    ImGui::Text("source: %d -> %d vertices", source_->loaded_mesh->num_vertices(),
                source_->mesh.num_vertices());
  else if (source_)
    ImGui::Text("source: %d vertices, %d faces", source_->mesh.num_vertices(),
                source_->mesh.num_faces());
  if (shown_frame_) {
    const auto holes = shown_frame_->quality.find("holes_capped");
    if (holes != shown_frame_->quality.end())
      ImGui::Text("frame %d: %d vertices, %d caps", shown_frame_->index,
                  shown_frame_->file_vertices(), static_cast<int>(holes->second));
    else if (shown_frame_->quality.count("decimated_from"))
      ImGui::Text("frame %d: %d -> %d vertices", shown_frame_->index, shown_frame_->file_vertices(),
                  shown_frame_->mesh->num_vertices());
    else
      ImGui::Text("frame %d: %d vertices%s", shown_frame_->index,
                  shown_frame_->mesh->num_vertices(),
                  shown_frame_->mesh->is_point_set() ? " (points)" : "");
  }

  // Per-frame quality (e.g. bone-length error) from FrameResult::quality.
  const auto frames = worker_.frames();
  std::set<std::string> keys;
  for (const auto& f : frames)
    if (f)
      for (const auto& [k, v] : f->quality) keys.insert(k);
  if (keys.empty()) {
    ImGui::TextDisabled("No per-frame quality figures yet.");
    return;
  }
  if (!keys.count(quality_key_)) quality_key_ = *keys.begin();
  ImGui::SetNextItemWidth(-1);
  if (ImGui::BeginCombo("##quality", quality_key_.c_str())) {
    for (const auto& k : keys)
      if (ImGui::Selectable(k.c_str(), k == quality_key_)) quality_key_ = k;
    ImGui::EndCombo();
  }
  std::vector<float> values(frames.size(), 0.0f);
  float lo = 0.0f, hi = 0.0f;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (!frames[i]) continue;
    const auto it = frames[i]->quality.find(quality_key_);
    if (it == frames[i]->quality.end() || !std::isfinite(it->second)) continue;
    values[i] = static_cast<float>(it->second);
    lo = std::min(lo, values[i]);
    hi = std::max(hi, values[i]);
  }
  ImGui::PlotLines("##quality plot", values.data(), static_cast<int>(values.size()), 0, "per frame",
                   lo, hi > lo ? hi : lo + 1.0f, ImVec2(-1, 64));
}

void Viewer::draw_timeline(const glm::ivec2& /*viewport*/) {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(kMargin, io.DisplaySize.y - kTimelineHeight - kMargin),
                          ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(io.DisplaySize.x - 2 * kMargin, kTimelineHeight),
                           ImGuiCond_Always);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize |
                                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoScrollbar |
                                 ImGuiWindowFlags_NoCollapse;
  if (!ImGui::Begin("Timeline", nullptr, flags)) {
    ImGui::End();
    return;
  }
  {
    const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    const ImVec2 scale = io.DisplayFramebufferScale;
    panel_backgrounds_.push_back(
        {{pos.x * scale.x, pos.y * scale.y},
         {(pos.x + size.x) * scale.x, (pos.y + size.y) * scale.y},
         {kPanelBackground[0], kPanelBackground[1], kPanelBackground[2], kPanelBackground[3]}});
  }
  const int count = frame_count();
  if (ImGui::Button("|<")) set_frame(0);
  ImGui::SameLine();
  if (ImGui::Button("<")) set_frame(playback_.frame - 1);
  ImGui::SameLine();
  if (ImGui::Button(playback_.playing ? "Pause" : "Play ", ImVec2(52, 0)))
    playback_.playing = !playback_.playing;
  ImGui::SameLine();
  if (ImGui::Button(">")) set_frame(playback_.frame + 1);
  ImGui::SameLine();
  if (ImGui::Button(">|")) set_frame(count - 1);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90.0f);
  ImGui::SliderFloat("speed", &playback_.speed, 0.1f, 4.0f, "%.2fx");
  ImGui::SameLine();
  ImGui::Checkbox("loop", &playback_.loop);
  ImGui::SameLine();
  int frame = playback_.frame;
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderInt("##frame", &frame, 0, std::max(count - 1, 0), "frame %d")) set_frame(frame);

  // Strip: one cell per frame, coloured by its state; click or drag to scrub.
  const std::vector<FrameState> states = worker_.frame_states();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x, height = 16.0f;
  ImGui::InvisibleButton("##strip", ImVec2(std::max(width, 1.0f), height));
  if (ImGui::IsItemActive() && count > 0) {
    const float t = (io.MousePos.x - origin.x) / std::max(width, 1.0f);
    set_frame(static_cast<int>(std::floor(t * count)));
  }
  ImDrawList* draw = ImGui::GetWindowDrawList();
  for (int i = 0; i < count; ++i) {
    const float x0 = origin.x + width * i / count, x1 = origin.x + width * (i + 1) / count;
    const FrameState s = i < static_cast<int>(states.size()) ? states[i] : FrameState::Pending;
    draw->AddRectFilled(ImVec2(x0, origin.y),
                        ImVec2(std::max(x1 - 1.0f, x0 + 1.0f), origin.y + height), state_color(s));
  }
  if (count > 0) {
    const float x = origin.x + width * (playback_.frame + 0.5f) / count;
    draw->AddLine(ImVec2(x, origin.y - 2), ImVec2(x, origin.y + height + 2),
                  IM_COL32(255, 255, 255, 255), 2.0f);
  }
  const char* name = playback_.frame < count ? request_.frames[playback_.frame].c_str() : "";
  const bool ready = shown_frame_ && shown_frame_->index == playback_.frame;
  ImGui::TextDisabled("%s%s", name, ready ? "" : "  (not ready: showing the last ready frame)");
  ImGui::End();
}

void Viewer::handle_view_input(const glm::ivec2& viewport) {
  ImGuiIO& io = ImGui::GetIO();
  const glm::vec2 scale(io.DisplayFramebufferScale.x, io.DisplayFramebufferScale.y);
  const glm::vec2 mouse = glm::vec2(io.MousePos.x, io.MousePos.y) * scale;
  const glm::vec2 delta = glm::vec2(io.MouseDelta.x, io.MouseDelta.y) * scale;
  frame_times_ms_.push_back(1000.0f * io.DeltaTime);
  if (frame_times_ms_.size() > 240) frame_times_ms_.pop_front();
  if (!io.WantCaptureMouse) {
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) dragging_ = false;
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
      dragging_ = true;
      if (io.KeyShift)
        camera_.pan(delta, viewport);
      else
        camera_.orbit(-delta.x * 0.008f, delta.y * 0.008f);
    }
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
        ImGui::IsMouseDragging(ImGuiMouseButton_Middle))
      camera_.pan(delta, viewport);
    if (io.MouseWheel != 0.0f) camera_.zoom(std::pow(0.88f, io.MouseWheel));
    if (ImGui::IsMouseReleased(ImGuiMouseButton_Left) && !dragging_)
      selected_joint_ = pick_joint(mouse, viewport);
  }
  if (!io.WantCaptureKeyboard) {
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space)))
      playback_.playing = !playback_.playing;
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_LeftArrow))) set_frame(playback_.frame - 1);
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_RightArrow)))
      set_frame(playback_.frame + 1);
    if (ImGui::IsKeyPressed('F', false)) framed_ = false;
  }
}

}  // namespace bsc::viewer
