#include "job.h"

#include <chrono>

#include "errors.h"
#include "source_skeleton.h"

namespace bsc {
namespace {

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

std::shared_ptr<const SourceResult> prepare_source(const std::string& source_file, const JobOptions& options,
                                                   const CancelToken& cancel, const ProgressCallback& progress) {
  auto source = std::make_shared<SourceResult>();
  source->file = source_file;
  const auto start = std::chrono::steady_clock::now();
  if (progress) progress({"load source", 0, 1});
  LoadedMesh loaded = load_mesh(source_file, options.load);
  source->mesh = std::move(loaded.mesh);
  source->file_index = std::move(loaded.file_index);
  for (const auto& f : loaded.report.findings)
    if (f.severity != Severity::Info) source->notes.push_back(source_file + ": " + f.message);
  source->timings_ms["load"] = elapsed_ms(start);
  if (progress) progress({"load source", 1, 1});
  cancel.throw_if_cancelled();

  // The skeleton stage: extracted (contraction, surgery, joints), or the given skeleton's
  // vertex groups.
  SourceSkeletonOptions skeleton_options;
  skeleton_options.threads = options.threads;
  SourceSkeleton skeleton;
  if (options.source_skeleton_file.empty()) {
    skeleton = extract_source_skeleton(source->mesh, skeleton_options, &cancel,
                                       [&](const std::string& stage, int done, int total) {
                                         if (progress) progress({"skeleton: " + stage, done, total});
                                       });
  } else {
    if (progress) progress({"skeleton: vertex groups", 0, 1});
    std::vector<int> file_vertex_joint;
    const Skeleton given = read_skeleton(options.source_skeleton_file, &file_vertex_joint);
    skeleton = fit_given_skeleton(source->mesh, given, skeleton_options, &cancel);
    if (!file_vertex_joint.empty())
      skeleton.notes.push_back(options.source_skeleton_file + ": its vertex_joint is not used; the vertex groups are computed");
    if (progress) progress({"skeleton: vertex groups", 1, 1});
  }
  source->skeleton = std::move(skeleton.skeleton);
  source->vertex_joint = std::move(skeleton.vertex_joint);
  source->joint_groups = std::move(skeleton.joint_groups);
  for (auto& note : skeleton.notes) source->notes.push_back(std::move(note));
  for (const auto& [stage, ms] : skeleton.timings_ms) source->timings_ms["skeleton: " + stage] = ms;
  Eigen::VectorXf joint_field(source->vertex_joint.size());
  for (size_t v = 0; v < source->vertex_joint.size(); ++v) joint_field[v] = static_cast<float>(source->vertex_joint[v]);
  source->fields["joint"] = std::move(joint_field);
  return source;
}

std::shared_ptr<const FrameResult> process_frame(const SourceResult& /*source*/, int index, const std::string& file,
                                                 Mesh target, const JobOptions& /*options*/,
                                                 const CancelToken& cancel) {
  auto frame = std::make_shared<FrameResult>();
  frame->index = index;
  frame->file = file;
  frame->mesh = std::move(target);
  cancel.throw_if_cancelled();
  return frame;
}

Rig assemble_rig(const SourceResult& source, const std::vector<std::shared_ptr<const FrameResult>>& frames,
                 const JobOptions& options) {
  Rig rig;
  rig.source_file = source.file;
  rig.bind_mesh = source.mesh;
  rig.skeleton = source.skeleton;
  rig.weights = source.weights;
  rig.fps = options.fps;
  for (const auto& f : frames) {
    if (!f || !f->ok() || f->global.empty()) continue;
    rig.frames.push_back({f->file, f->global});
  }
  return rig;
}

}  // namespace bsc
