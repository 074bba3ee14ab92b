#include "synthetic_rig.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "test_support.h"

namespace bsc::test {
namespace {

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

struct MeshBuilder {
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector3i> F;
  std::vector<std::vector<std::pair<int, double>>> influences;

  // Capsule from `a` along `dir` (its length), radius r; weight(s) gives a vertex's
  // influences from its parameter s in [0, 1] along the axis.
  void add_capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& dir, double r, int rings,
                   int segments,
                   const std::function<std::vector<std::pair<int, double>>(double)>& weight) {
    const double length = dir.norm();
    const Mesh c = capsule(length, r, rings, segments);
    const Eigen::Quaterniond turn =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitY(), dir);
    const int base = static_cast<int>(V.size());
    for (int i = 0; i < c.num_vertices(); ++i) {
      const Eigen::Vector3d local = c.V.row(i).transpose();
      V.push_back(a + turn * local);
      influences.push_back(weight(std::clamp(local.y() / length, 0.0, 1.0)));
    }
    for (int f = 0; f < c.num_faces(); ++f) F.push_back(c.F.row(f).transpose().array() + base);
  }

  void fill(Rig& rig) const {
    rig.bind_mesh.V.resize(static_cast<Eigen::Index>(V.size()), 3);
    for (size_t i = 0; i < V.size(); ++i) rig.bind_mesh.V.row(i) = V[i].transpose();
    rig.bind_mesh.F.resize(static_cast<Eigen::Index>(F.size()), 3);
    for (size_t i = 0; i < F.size(); ++i) rig.bind_mesh.F.row(i) = F[i].transpose();
    const int n = static_cast<int>(V.size());
    rig.weights.joints.setZero(n, kMaxInfluences);
    rig.weights.weights.setZero(n, kMaxInfluences);
    for (int i = 0; i < n; ++i) {
      auto list = influences[i];
      std::sort(list.begin(), list.end(),
                [](const auto& x, const auto& y) { return x.second > y.second; });
      list.resize(std::min<size_t>(list.size(), kMaxInfluences));
      double sum = 0;
      for (const auto& [j, w] : list) sum += w;
      for (size_t k = 0; k < list.size(); ++k) {
        rig.weights.joints(i, k) = list[k].first;
        rig.weights.weights(i, k) = list[k].second / sum;
      }
    }
  }
};

void add_frames(Rig& rig, int frames, const PoseFunction& pose, double drift) {
  for (int k = 0; k < frames; ++k) {
    const double phase = 2 * M_PI * k / std::max(frames, 1);
    const Eigen::Vector3d offset =
        drift *
        Eigen::Vector3d(std::sin(phase), 0.5 * std::sin(2 * phase), 0.3 * std::cos(phase) - 0.3);
    rig.frames.push_back({"synthetic/frame_" + std::to_string(k) + ".obj",
                          forward_kinematics(rig.skeleton, pose, offset, k)});
  }
}

}  // namespace

std::vector<RigidTransform> forward_kinematics(const Skeleton& skeleton,
                                               const PoseFunction& rotation,
                                               const Eigen::Vector3d& root_offset, int frame) {
  std::vector<RigidTransform> global(skeleton.size());
  for (int j : skeleton.topological_order()) {
    const Joint& joint = skeleton.joints[j];
    RigidTransform local;
    local.rotation = rotation(j, frame).normalized();
    if (joint.parent < 0) {
      local.translation = joint.position + root_offset;
      global[j] = local;
    } else {
      local.translation = joint.position - skeleton.joints[joint.parent].position;
      global[j] = global[joint.parent] * local;
    }
  }
  return global;
}

PoseFunction swinging_pose(int joints, int frames, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0, 2 * M_PI);
  std::vector<Eigen::Vector3d> axes(joints);
  std::vector<double> phases(joints);
  for (int j = 0; j < joints; ++j) {
    axes[j] = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    phases[j] = uniform(rng);
  }
  return [=](int j, int k) {
    const double angle = amplitude * std::sin(2 * M_PI * k / std::max(frames, 1) + phases[j]);
    return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axes[j]));
  };
}

Rig capsule_tree_rig(const Skeleton& skeleton, int frames, double fps, int rings, int segments,
                     unsigned seed) {
  Rig rig;
  rig.source_file = "synthetic/tree_source.obj";
  rig.skeleton = skeleton;
  rig.fps = fps;
  const auto children = skeleton.children();
  MeshBuilder mesh;
  for (int j = 0; j < skeleton.size(); ++j) {
    const int p = skeleton.joints[j].parent;
    if (p < 0) continue;
    const int g = skeleton.joints[p].parent;
    const Eigen::Vector3d a = skeleton.joints[p].position, dir = skeleton.joints[j].position - a;
    mesh.add_capsule(a, dir, 0.25 * dir.norm(), rings, segments, [=](double s) {
      const double to_child = 0.5 * smoothstep((s - 0.6) / 0.4);
      const double to_grandparent = g >= 0 ? 0.3 * smoothstep((0.4 - s) / 0.4) : 0.0;
      std::vector<std::pair<int, double>> w{{p, 1 - to_child - to_grandparent}};
      if (to_child > 0) w.push_back({j, to_child});
      if (to_grandparent > 0) w.push_back({g, to_grandparent});
      return w;
    });
  }
  for (int j = 0; j < skeleton.size(); ++j) {  // a cap past every leaf, driven by the leaf
    if (!children[j].empty()) continue;
    const int p = skeleton.joints[j].parent;
    const Eigen::Vector3d incoming =
        p >= 0 ? Eigen::Vector3d(skeleton.joints[j].position - skeleton.joints[p].position)
               : Eigen::Vector3d(0, 0.6, 0);
    const Eigen::Vector3d dir = 0.5 * incoming;
    mesh.add_capsule(skeleton.joints[j].position, dir, 0.5 * dir.norm(), rings, segments,
                     [=](double s) {
                       const double to_parent = p >= 0 ? 0.3 * smoothstep((0.4 - s) / 0.4) : 0.0;
                       std::vector<std::pair<int, double>> w{{j, 1 - to_parent}};
                       if (to_parent > 0) w.push_back({p, to_parent});
                       return w;
                     });
  }
  mesh.fill(rig);
  add_frames(rig, frames, swinging_pose(skeleton.size(), frames, 0.6, seed), 0.2);
  return rig;
}

Rig capsule_chain_rig(int joints, int frames, double fps, double length) {
  Rig rig;
  rig.source_file = "synthetic/chain_source.obj";
  rig.fps = fps;
  const double seg = length / joints;
  for (int j = 0; j < joints; ++j)
    rig.skeleton.joints.push_back(
        {"bone_" + std::to_string(j), j - 1, Eigen::Vector3d(0, j * seg, 0)});
  rig.bind_mesh = capsule(length, 0.12 * length, 6, 16);
  const int n = rig.bind_mesh.num_vertices();
  rig.weights.joints.setZero(n, kMaxInfluences);
  rig.weights.weights.setZero(n, kMaxInfluences);
  for (int i = 0; i < n; ++i) {
    const double y = std::clamp(rig.bind_mesh.V(i, 1), 0.0, length);
    std::vector<std::pair<double, int>> w;
    for (int j = 0; j < joints; ++j) {
      const double d = (y - (j + 0.5) * seg) / (0.5 * seg);
      w.push_back({std::exp(-d * d), j});
    }
    std::sort(w.rbegin(), w.rend());
    const int m = std::min(joints, kMaxInfluences);
    double sum = 0;
    for (int k = 0; k < m; ++k) sum += w[k].first;
    for (int k = 0; k < m; ++k) {
      rig.weights.joints(i, k) = w[k].second;
      rig.weights.weights(i, k) = w[k].first / sum;
    }
  }
  // Bend about z and twist about y, phases shifted along the chain.
  const PoseFunction pose = [=](int j, int k) {
    const double t = 2 * M_PI * k / std::max(frames, 1);
    return Eigen::Quaterniond(
        Eigen::AngleAxisd(0.5 * std::sin(t + 0.7 * j), Eigen::Vector3d::UnitZ()) *
        Eigen::AngleAxisd(0.4 * std::cos(t - 0.3 * j), Eigen::Vector3d::UnitY()));
  };
  add_frames(rig, frames, pose, 0.3);
  return rig;
}

Skeleton chain_skeleton(int joints, double bone_length) {
  Skeleton s;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int j = 0; j < joints; ++j) {
    s.joints.push_back({"link_" + std::to_string(j), j - 1, p});
    const double side = (j % 2 == 0) ? 0.35 : -0.35;
    p += bone_length * Eigen::Vector3d(side, 1, 0.2 * side).normalized();
  }
  return s;
}

Skeleton binary_tree_skeleton(int depth, double trunk_length) {
  Skeleton s;
  s.joints.push_back({"root", -1, Eigen::Vector3d::Zero()});
  struct Branch {
    int joint;
    Eigen::Vector3d direction;
    double length;
    int level;
  };
  std::vector<Branch> open{{0, Eigen::Vector3d::UnitY(), trunk_length, 1}};
  for (size_t k = 0; k < open.size(); ++k) {
    const Branch b = open[k];
    if (b.level >= depth) continue;
    // Two children, spread by +-35 degrees in a plane that turns by 90 degrees per level.
    const Eigen::Vector3d side =
        (b.level % 2 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ());
    for (int c = 0; c < 2; ++c) {
      const Eigen::Vector3d axis = b.direction.cross(side).normalized();
      const Eigen::Vector3d d =
          Eigen::AngleAxisd((c ? 1 : -1) * 35.0 * M_PI / 180, axis) * b.direction;
      const int index = s.size();
      s.joints.push_back({"branch_" + std::to_string(index), b.joint,
                          s.joints[b.joint].position + b.length * b.direction});
      open.push_back({index, d.normalized(), 0.8 * b.length, b.level + 1});
    }
  }
  return s;
}

Rig single_bone_rig(int frames, double fps) {
  Rig rig;
  rig.source_file = "synthetic/single_source.obj";
  rig.fps = fps;
  rig.skeleton.joints.push_back({"root", -1, Eigen::Vector3d(0, 0, 0)});
  rig.bind_mesh = capsule(1.0, 0.2, 6, 12);
  const int n = rig.bind_mesh.num_vertices();
  rig.weights.joints.setZero(n, kMaxInfluences);
  rig.weights.weights.setZero(n, kMaxInfluences);
  rig.weights.weights.col(0).setOnes();
  add_frames(rig, frames, swinging_pose(1, frames, 1.2, 3), 0.5);
  return rig;
}

double max_skinning_difference(const Rig& a, const Rig& b) {
  double worst = 0;
  for (size_t k = 0; k < std::min(a.frames.size(), b.frames.size()); ++k) {
    const Vertices va = skin_vertices(a, a.frames[k].global),
                   vb = skin_vertices(b, b.frames[k].global);
    worst = std::max(worst, (va - vb).rowwise().norm().maxCoeff());
  }
  return worst;
}

}  // namespace bsc::test
