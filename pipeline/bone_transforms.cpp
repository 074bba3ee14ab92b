#include "bone_transforms.h"

#include "procrustes.h"

namespace bsc {

std::vector<RigidTransform> bone_transforms(const Skeleton& skeleton, const Vertices& source_V,
                                            const Vertices& mapped_V, const std::vector<int>& region,
                                            const Vertices& joints, const Eigen::VectorXd& weights) {
  const int J = skeleton.size();
  std::vector<Eigen::Matrix3d> H(J, Eigen::Matrix3d::Zero());
  std::vector<int> count(J, 0);
  for (Eigen::Index i = 0; i < source_V.rows(); ++i) {
    const int j = region[i];
    const double w = weights.size() ? weights[i] : 1.0;
    const Eigen::Vector3d a = source_V.row(i).transpose() - skeleton.joints[j].position;
    const Eigen::Vector3d b = mapped_V.row(i).transpose() - joints.row(j).transpose();
    H[j] += w * a * b.transpose();
    ++count[j];
  }
  std::vector<RigidTransform> global(J);
  for (int j : skeleton.topological_order()) {
    const int p = skeleton.joints[j].parent;
    Eigen::Matrix3d R;
    if (count[j] >= 3) R = rotation_from_covariance(H[j]);
    else R = p >= 0 ? global[p].rotation.toRotationMatrix() : Eigen::Matrix3d::Identity();
    global[j].rotation = Eigen::Quaterniond(R).normalized();
    global[j].translation = joints.row(j).transpose();
  }
  return global;
}

}  // namespace bsc
