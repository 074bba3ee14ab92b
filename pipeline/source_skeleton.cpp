#include "source_skeleton.h"

#include "stopwatch.h"
#include "vertex_groups.h"
#include "winding_number.h"

namespace bsc {
SourceSkeleton extract_source_skeleton(const Mesh& mesh, const SourceSkeletonOptions& options,
                                       const CancelToken* cancel, const SkeletonProgress& progress) {
  SourceSkeleton out;
  out.extracted = true;
  auto t = StageClock::now();
  const ContractionResult contraction = contract_mesh(
      mesh, options.contraction, cancel, [&](int done, int total) {
        if (progress) progress("contraction", done, total);
      });
  out.timings_ms["contraction"] = ms_since(t);
  out.contracted = contraction.V;
  if (contraction.volume_ratio > 1e-3)
    out.notes.push_back("contraction stopped (" + contraction.stop_reason + ") at volume ratio " +
                        std::to_string(contraction.volume_ratio) + "; the skeleton may be rough");
  if (cancel) cancel->throw_if_cancelled();

  if (progress) progress("surgery", 0, 1);
  t = StageClock::now();
  out.curve = collapse_to_curve_skeleton(contraction.V, mesh.F, options.surgery, cancel);
  refine_embedding(out.curve, mesh.V, contraction.V, mesh.F);
  out.timings_ms["surgery"] = ms_since(t);
  out.curve_nodes = out.curve.num_nodes();
  for (const auto& a : out.curve.adjacency()) {
    out.curve_ends += a.size() == 1;
    out.curve_branches += a.size() >= 3;
  }
  if (progress) progress("surgery", 1, 1);
  if (cancel) cancel->throw_if_cancelled();

  if (progress) progress("joints", 0, 1);
  t = StageClock::now();
  JointSkeletonResult joints = build_joint_skeleton(mesh, out.curve, options.joints);
  out.timings_ms["joints"] = ms_since(t);
  if (progress) progress("joints", 1, 1);
  out.skeleton = std::move(joints.skeleton);
  out.vertex_joint = std::move(joints.groups.vertex_joint);
  out.joint_groups = std::move(joints.groups.joint_groups);
  out.human = joints.human;
  for (auto& n : joints.notes) out.notes.push_back(std::move(n));
  return out;
}

SourceSkeleton fit_given_skeleton(const Mesh& mesh, const Skeleton& given, const SourceSkeletonOptions& options,
                                  const CancelToken* cancel) {
  SourceSkeleton out;
  out.skeleton = given;
  if (cancel) cancel->throw_if_cancelled();
  const auto t = StageClock::now();
  const auto coords = nearest_visible_bones(mesh, given, options.threads);
  VertexGroupOptions group_options = options.joints.groups;
  group_options.end_caps = false;
  VertexGroups groups = groups_from_bone_coordinates(given, mesh.V, coords, group_options);
  out.timings_ms["groups"] = ms_since(t);
  out.vertex_joint = std::move(groups.vertex_joint);
  out.joint_groups = std::move(groups.joint_groups);
  const Eigen::VectorXd w = winding_numbers(mesh.V, mesh.F, given.positions(), options.threads);
  std::string outside;
  for (int j = 0; j < given.size(); ++j)
    if (!is_inside(w[j])) outside += (outside.empty() ? "" : ", ") + given.joints[j].name;
  if (!outside.empty()) out.notes.push_back("given joint(s) outside the surface: " + outside);
  int empty = 0;
  for (const auto& g : out.joint_groups) empty += g.empty();
  if (empty > 0) out.notes.push_back(std::to_string(empty) + " given joint(s) own no vertex");
  return out;
}

}  // namespace bsc
