// GPU linear blend skinning (shaders/mesh.vert) agrees with the pipeline's CPU skinning
// (rig.h skin_vertices) for many joints, and the skinned mesh is drawn where it went.
#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>
#include <random>

#include "headless_context.h"
#include "render_target.h"
#include "renderer.h"
#include "rig.h"
#include "test_support.h"

namespace bsc::engine {
namespace {

// Skinning matrix of joint j: G_j * translate(-p_j) (rig.h's bind convention).
glm::mat4 skinning_matrix(const RigidTransform& g, const Eigen::Vector3d& bind) {
  const Eigen::Matrix3d r = g.rotation.toRotationMatrix();
  const Eigen::Vector3d t = g.translation - r * bind;
  glm::mat4 m(1.0f);
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) m[c][row] = static_cast<float>(r(row, c));
  for (int row = 0; row < 3; ++row) m[3][row] = static_cast<float>(t(row));
  return m;
}

class EngineSkinning : public ::testing::Test {
 protected:
  void SetUp() override {
    context_ = create_headless_context();
    renderer_ = std::make_unique<Renderer>();
  }
  std::unique_ptr<HeadlessContext> context_;
  std::unique_ptr<Renderer> renderer_;
};

TEST_F(EngineSkinning, GpuMatchesCpuWith160Joints) {
  constexpr int kJoints = 160;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Rig rig;
  rig.bind_mesh = test::icosphere(3, 1.0);
  const int n = rig.bind_mesh.num_vertices();
  for (int j = 0; j < kJoints; ++j) {
    Joint joint;
    joint.name = std::to_string(j);  // (`"j" + to_string` trips GCC 12's -Wrestrict)
    joint.parent = j - 1;
    joint.position = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    rig.skeleton.joints.push_back(joint);
  }
  rig.weights.joints.resize(n, kMaxInfluences);
  rig.weights.weights.resize(n, kMaxInfluences);
  std::uniform_int_distribution<int> any_joint(0, kJoints - 1);
  for (int i = 0; i < n; ++i) {
    double sum = 0;
    for (int k = 0; k < kMaxInfluences; ++k) {
      rig.weights.joints(i, k) = any_joint(rng);
      rig.weights.weights(i, k) = k == 3 ? 0.0 : 0.1 + std::abs(unit(rng));  // one unused slot
      sum += rig.weights.weights(i, k);
    }
    rig.weights.weights.row(i) /= sum;
  }
  // Make sure the highest joints are really used.
  rig.weights.joints(0, 0) = kJoints - 1;
  std::vector<RigidTransform> global(kJoints);
  for (auto& g : global) {
    g.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(
        unit(rng) * 3.0, Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized()));
    g.translation = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  }
  const Vertices expected = skin_vertices(rig, global);

  std::vector<float> positions;
  std::vector<uint32_t> triangles;
  std::vector<int32_t> joints;
  std::vector<float> weights;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(rig.bind_mesh.V(i, k)));
    for (int k = 0; k < kMaxInfluences; ++k) {
      joints.push_back(rig.weights.joints(i, k));
      weights.push_back(static_cast<float>(rig.weights.weights(i, k)));
    }
  }
  for (int f = 0; f < rig.bind_mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) triangles.push_back(rig.bind_mesh.F(f, k));
  GpuMesh mesh;
  mesh.set_geometry(positions, triangles);
  mesh.set_skin(joints, weights);
  EXPECT_EQ(mesh.max_joint(), kJoints - 1);
  std::vector<glm::mat4> matrices;
  for (int j = 0; j < kJoints; ++j)
    matrices.push_back(skinning_matrix(global[j], rig.skeleton.joints[j].position));
  BoneTexture bones;
  bones.set(matrices);
  ASSERT_EQ(bones.count(), kJoints);

  const std::vector<float> gpu = renderer_->skinned_positions(mesh, bones);
  ASSERT_EQ(gpu.size(), 3u * n);
  double worst = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(gpu[3 * i + k] - expected(i, k)));
  EXPECT_LT(worst, 1e-4);

  // Without the last joint's matrix the mesh is not skinned (never reads past the texture).
  bones.set(std::span(matrices).first(kJoints - 1));
  const std::vector<float> unskinned = renderer_->skinned_positions(mesh, bones);
  for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(unskinned[k], positions[k]);
}

TEST_F(EngineSkinning, SkinnedMeshIsDrawnWhereTheBonesMovedIt) {
  // A small sphere fully bound to one joint at the origin, translated to the right.
  const Mesh s = test::icosphere(2, 0.2);
  std::vector<float> positions;
  std::vector<uint32_t> triangles;
  for (int i = 0; i < s.num_vertices(); ++i)
    for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(s.V(i, k)));
  for (int f = 0; f < s.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) triangles.push_back(s.F(f, k));
  std::vector<int32_t> joints(4 * s.num_vertices(), 0);
  std::vector<float> weights;
  for (int i = 0; i < s.num_vertices(); ++i) weights.insert(weights.end(), {1, 0, 0, 0});
  GpuMesh mesh;
  mesh.set_geometry(positions, triangles);
  mesh.set_skin(joints, weights);
  BoneTexture bones;
  const glm::mat4 moved = glm::translate(glm::mat4(1.0f), glm::vec3(0.6f, 0.0f, 0.0f));
  bones.set(std::span(&moved, 1));

  RenderTarget target(64, 64);
  target.bind();
  OrbitCamera camera;
  camera.yaw = camera.pitch = 0.0f;
  camera.frame({0, 0, 0}, 1.0f, 1.0f);
  const ViewParams view = camera.view({64, 64});
  MeshStyle style;
  style.lit = false;
  style.color = {1, 1, 1};
  style.bones = &bones;
  renderer_->begin_frame(view, Background{{0, 0, 0}, {0, 0, 0}});
  renderer_->draw_mesh(mesh, style);
  const Image image = target.read();
  const glm::vec3 at_origin = project_to_pixel(view, {0, 0, 0});
  const glm::vec3 at_moved = project_to_pixel(view, {0.6f, 0, 0});
  EXPECT_EQ(image.pixel(static_cast<int>(at_origin.x), static_cast<int>(at_origin.y))[0], 0);
  EXPECT_EQ(image.pixel(static_cast<int>(at_moved.x), static_cast<int>(at_moved.y))[0], 255);
}

}  // namespace
}  // namespace bsc::engine
