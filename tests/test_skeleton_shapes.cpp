// The skeleton stage on generated shapes: contraction, connectivity surgery, joint
// skeleton and vertex groups on a capsule (one chain), a star (one junction, four ends)
// and a torus (a loop).
#include <gtest/gtest.h>

#include <set>

#include "contraction.h"
#include "curve_skeleton.h"
#include "joint_skeleton.h"
#include "source_skeleton.h"
#include "test_support.h"
#include "validation.h"
#include "vertex_groups.h"
#include "voxel_shapes.h"
#include "winding_number.h"

namespace bsc {
namespace {

int count_degree(const Skeleton& s, int lo, int hi) {
  int n = 0;
  for (int d : joint_degrees(s)) n += d >= lo && d <= hi;
  return n;
}

bool has_note(const std::vector<std::string>& notes, const std::string& word) {
  for (const auto& n : notes)
    if (n.find(word) != std::string::npos) return true;
  return false;
}

TEST(VoxelStar, IsAClosedManifoldGenusZeroSurface) {
  const Mesh s = test::star(4);
  RawMesh raw;
  for (int v = 0; v < s.num_vertices(); ++v) raw.points.push_back(s.V.row(v).transpose());
  for (int f = 0; f < s.num_faces(); ++f) raw.triangles.push_back({s.F(f, 0), s.F(f, 1), s.F(f, 2)});
  const MeshReport r = inspect_mesh(raw, "star");
  EXPECT_FALSE(r.has_errors()) << r.first_error();
  EXPECT_TRUE(r.stats.closed);
  EXPECT_TRUE(r.stats.manifold);
  ASSERT_TRUE(r.stats.genus.has_value());
  EXPECT_EQ(*r.stats.genus, 0);
  EXPECT_GT(signed_volume(s.V, s.F), 0);
}

TEST(Contraction, CapsuleCollapsesOntoItsAxis) {
  const Mesh c = test::capsule(4.0, 0.5, 8, 24);
  int steps = 0;
  const ContractionResult r = contract_mesh(c, {}, nullptr, [&](int done, int) { steps = done; });
  EXPECT_LT(r.volume_ratio, 1e-3);
  EXPECT_LT(r.area_ratio, 0.05);
  EXPECT_EQ(steps, ContractionOptions{}.max_iterations);  // an early stop ends the bar too
  EXPECT_LE(r.iterations, steps);
  // Contracted vertices lie near the axis (x = z = 0), within a tenth of the radius.
  double off_axis = 0;
  for (int v = 0; v < c.num_vertices(); ++v) off_axis = std::max(off_axis, std::hypot(r.V(v, 0), r.V(v, 2)));
  EXPECT_LT(off_axis, 0.05);
  // It does not eat the ends: the contracted extent is most of the capsule's length.
  EXPECT_GT(r.V.col(1).maxCoeff() - r.V.col(1).minCoeff(), 0.75 * 4.0);
}

TEST(Contraction, IsScaleInvariant) {
  const Mesh c = test::capsule(3.0, 0.5, 6, 16);
  Mesh big = c;
  big.V *= 40.0;
  const ContractionResult a = contract_mesh(c), b = contract_mesh(big);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_LT((a.V * 40.0 - b.V).cwiseAbs().maxCoeff(), 1e-6 * 40.0 * 3.0);
}

TEST(Contraction, CancelStopsBeforeTheFirstStep) {
  CancelToken cancel;
  cancel.cancel();
  EXPECT_THROW(contract_mesh(test::icosphere(2), {}, &cancel), Cancelled);
}

TEST(CurveSkeleton, EveryVertexHasAnOwnerAndNoFaceSurvives) {
  const Mesh c = test::capsule(4.0, 0.5, 8, 24);
  const ContractionResult r = contract_mesh(c);
  const CurveSkeleton s = collapse_to_curve_skeleton(r.V, c.F);
  ASSERT_EQ(static_cast<int>(s.vertex_node.size()), c.num_vertices());
  std::set<int> owners(s.vertex_node.begin(), s.vertex_node.end());
  for (int n : s.vertex_node) {
    ASSERT_GE(n, 0);
    ASSERT_LT(n, s.num_nodes());
  }
  EXPECT_EQ(static_cast<int>(owners.size()), s.num_nodes());  // every node owns its own vertex at least
  // A 1D skeleton: a tree of edges, and for a capsule a single chain.
  EXPECT_EQ(s.cycle_count(), 0);
  const auto adj = s.adjacency();
  int ends = 0;
  for (const auto& a : adj) {
    EXPECT_LE(a.size(), 2u);
    ends += a.size() == 1;
  }
  EXPECT_EQ(ends, 2);
  EXPECT_EQ(static_cast<int>(s.edges.size()), s.num_nodes() - 1);
}

TEST(CurveSkeleton, RefinementCentresNodesInTheCapsule) {
  const Mesh c = test::capsule(4.0, 0.5, 8, 24);
  const ContractionResult r = contract_mesh(c);
  CurveSkeleton s = collapse_to_curve_skeleton(r.V, c.F);
  refine_embedding(s, c.V, r.V, c.F);
  for (int n = 0; n < s.num_nodes(); ++n) EXPECT_LT(std::hypot(s.nodes(n, 0), s.nodes(n, 2)), 0.05);
}

TEST(CurveSkeleton, TorusKeepsItsLoop) {
  const Mesh t = test::torus(64, 16, 1.0, 0.25);
  const ContractionResult r = contract_mesh(t);
  const CurveSkeleton s = collapse_to_curve_skeleton(r.V, t.F);
  EXPECT_EQ(s.cycle_count(), 1);
}

TEST(JointSkeleton, CapsuleGivesOneStraightChain) {
  const Mesh c = test::capsule(4.0, 0.5, 8, 24);
  const SourceSkeleton s = extract_source_skeleton(c);
  ASSERT_TRUE(validate_hierarchy(s.skeleton.parents()).empty());
  EXPECT_EQ(count_degree(s.skeleton, 1, 1), 2);   // two ends
  EXPECT_EQ(count_degree(s.skeleton, 3, 99), 0);  // no branch
  EXPECT_FALSE(s.human);
  EXPECT_TRUE(has_note(s.notes, "extremities"));
  // Straight: every joint on the axis, inside the surface.
  const Eigen::VectorXd w = winding_numbers(c.V, c.F, s.skeleton.positions());
  for (int j = 0; j < s.skeleton.size(); ++j) {
    EXPECT_LT(std::hypot(s.skeleton.joints[j].position.x(), s.skeleton.joints[j].position.z()), 0.05);
    EXPECT_TRUE(is_inside(w[j])) << s.skeleton.joints[j].name;
  }
}

TEST(JointSkeleton, StarGivesFourEndsAroundOneJunction) {
  const Mesh star = test::star(4);
  const SourceSkeleton s = extract_source_skeleton(star);
  ASSERT_TRUE(validate_hierarchy(s.skeleton.parents()).empty());
  EXPECT_EQ(count_degree(s.skeleton, 1, 1), 4);
  EXPECT_EQ(count_degree(s.skeleton, 3, 99), 1);
  // The junction is the root, at the body's centre (voxels 8..12 of 0.1: 1.05, 1.05, 1.05).
  const int root = s.skeleton.topological_order().front();
  EXPECT_EQ(joint_degrees(s.skeleton)[root], 4);
  EXPECT_LT((s.skeleton.joints[root].position - Eigen::Vector3d::Constant(1.05)).norm(), 0.15);
  // The four ends point along +-x and +-z, one each.
  std::set<int> directions;
  for (int j = 0; j < s.skeleton.size(); ++j) {
    if (joint_degrees(s.skeleton)[j] != 1) continue;
    const Eigen::Vector3d d = s.skeleton.joints[j].position - s.skeleton.joints[root].position;
    int axis = 0;
    d.cwiseAbs().maxCoeff(&axis);
    directions.insert(axis * 2 + (d[axis] > 0));
  }
  EXPECT_EQ(directions, (std::set<int>{0, 1, 4, 5}));
  const Eigen::VectorXd w = winding_numbers(star.V, star.F, s.skeleton.positions());
  for (int j = 0; j < s.skeleton.size(); ++j) EXPECT_TRUE(is_inside(w[j])) << s.skeleton.joints[j].name;
}

TEST(JointSkeleton, TorusDoesNotCrashAndReportsTheLoop) {
  const Mesh t = test::torus(64, 16, 1.0, 0.25);
  const SourceSkeleton s = extract_source_skeleton(t);
  EXPECT_TRUE(validate_hierarchy(s.skeleton.parents()).empty());
  EXPECT_GE(s.skeleton.size(), 2);
  EXPECT_TRUE(has_note(s.notes, "loop"));
  EXPECT_EQ(static_cast<int>(s.vertex_joint.size()), t.num_vertices());
}

TEST(VertexGroups, PartitionCoversEveryVertexAndCoresCentreOnTheirJoints) {
  const Mesh c = test::capsule(4.0, 0.5, 8, 32);
  const SourceSkeleton s = extract_source_skeleton(c);
  ASSERT_EQ(static_cast<int>(s.vertex_joint.size()), c.num_vertices());
  std::vector<int> count(s.skeleton.size(), 0);
  for (int j : s.vertex_joint) {
    ASSERT_GE(j, 0);
    ASSERT_LT(j, s.skeleton.size());
    ++count[j];
  }
  const auto degree = joint_degrees(s.skeleton);
  for (int j = 0; j < s.skeleton.size(); ++j) {
    EXPECT_GT(count[j], 0) << s.skeleton.joints[j].name;
    ASSERT_FALSE(s.joint_groups[j].empty());
    // An inner joint is the centroid of its core (the joints were moved there, and the
    // core found again around it is the same ring). An end joint was moved to its cap's
    // centroid, but the core carried is a ring around it: centred within a tenth of the
    // capsule's radius.
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int v : s.joint_groups[j]) centroid += c.V.row(v).transpose();
    centroid /= static_cast<double>(s.joint_groups[j].size());
    EXPECT_LT((centroid - s.skeleton.joints[j].position).norm(), degree[j] == 1 ? 0.05 : 1e-9)
        << s.skeleton.joints[j].name;
  }
  // Each vertex belongs to the nearer end of its bone: no vertex is much farther from its
  // joint than from the nearest joint (along the straight capsule).
  for (int v = 0; v < c.num_vertices(); ++v) {
    double nearest = 1e9;
    for (const auto& j : s.skeleton.joints) nearest = std::min(nearest, std::abs(j.position.y() - c.V(v, 1)));
    const double own = std::abs(s.skeleton.joints[s.vertex_joint[v]].position.y() - c.V(v, 1));
    EXPECT_LT(own, nearest + 0.1) << v;
  }
}

TEST(VertexGroups, GivenSkeletonKeepsNamesAndAssignsNearestVisibleBones) {
  // Two capsules' worth: a bent "arm" skeleton inside a star's +x and +z limbs.
  const Mesh star = test::star(4);
  Skeleton given;
  given.joints = {{"centre", -1, Eigen::Vector3d(1.05, 1.05, 1.05)},
                  {"east", 0, Eigen::Vector3d(2.0, 1.05, 1.05)},
                  {"north", 0, Eigen::Vector3d(1.05, 1.05, 2.0)},
                  {"west", 0, Eigen::Vector3d(0.1, 1.05, 1.05)},
                  {"south", 0, Eigen::Vector3d(1.05, 1.05, 0.1)}};
  const SourceSkeleton s = fit_given_skeleton(star, given);
  ASSERT_EQ(s.skeleton.size(), 5);
  for (int j = 0; j < 5; ++j) EXPECT_EQ(s.skeleton.joints[j].name, given.joints[j].name);
  // Vertices at the far end of the +x limb belong to "east", of +z to "north".
  for (int v = 0; v < star.num_vertices(); ++v) {
    const Eigen::Vector3d p = star.V.row(v).transpose();
    if (p.x() > 1.9) {
      EXPECT_EQ(s.vertex_joint[v], 1);
    }
    if (p.z() > 1.9) {
      EXPECT_EQ(s.vertex_joint[v], 2);
    }
    if (p.x() < 0.2) {
      EXPECT_EQ(s.vertex_joint[v], 3);
    }
  }
}

TEST(VertexGroups, AVertexDoesNotSeeABoneThroughTheOutside) {
  // Two parallel capsules side by side (as one mesh, two components): the bone of the
  // other capsule is nearer for the facing vertices only when seen through the air.
  Mesh a = test::capsule(2.0, 0.3, 6, 16), b = a;
  b.V.col(0).array() += 0.7;
  Mesh both;
  both.V.resize(a.V.rows() + b.V.rows(), 3);
  both.V << a.V, b.V;
  both.F.resize(a.F.rows() + b.F.rows(), 3);
  both.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  Skeleton given;
  // Bone a sits off-centre, away from b: for a's vertices facing b, b's bone is nearer.
  given.joints = {{"a0", -1, Eigen::Vector3d(-0.2, 0.0, 0)}, {"a1", 0, Eigen::Vector3d(-0.2, 2.0, 0)},
                  {"b0", 1, Eigen::Vector3d(0.45, 2.0, 0)}, {"b1", 2, Eigen::Vector3d(0.45, 0.0, 0)}};
  const auto coords = nearest_visible_bones(both, given);
  int wrong = 0, tempted = 0;
  for (int v = 0; v < both.num_vertices(); ++v) {
    const bool in_a = v < a.num_vertices();
    const int bone = coords[v].joint;  // 1: a's bone, 2: the bridge a1-b0, 3: b's bone
    if (std::abs(both.V(v, 1) - 1.0) > 0.5) continue;  // the middle, away from the bridge
    if (in_a && bone == 3) ++wrong;
    if (!in_a && bone == 1) ++wrong;
    const Eigen::Vector3d p = both.V.row(v).transpose();
    if (in_a && (p - Eigen::Vector3d(0.45, p.y(), 0)).norm() < (p - Eigen::Vector3d(-0.2, p.y(), 0)).norm()) ++tempted;
  }
  EXPECT_GT(tempted, 10);  // the test means something: many of a's vertices are nearer b's bone
  EXPECT_EQ(wrong, 0);
}

}  // namespace
}  // namespace bsc
