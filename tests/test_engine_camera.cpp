// Camera framing, orbit/pan/zoom and joint picking by rays (CPU, no context needed).
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "camera.h"
#include "colormap.h"
#include "geometry.h"

namespace bsc::engine {
namespace {

TEST(EngineCamera, FramingKeepsTheBoundingSphereInView) {
  for (float aspect : {0.5f, 1.0f, 16.0f / 9.0f}) {
    for (float yaw : {0.0f, 1.0f, 2.5f}) {
      OrbitCamera camera;
      camera.yaw = yaw;
      const glm::vec3 centre(3, -1, 2);
      const float radius = 0.7f;
      camera.frame(centre, radius, aspect);
      const glm::ivec2 viewport(static_cast<int>(400 * aspect), 400);
      const ViewParams view = camera.view(viewport);
      // Points on the sphere in every direction stay inside the viewport and the depth range.
      for (const glm::vec3 d : {glm::vec3(1, 0, 0), glm::vec3(-1, 0, 0), glm::vec3(0, 1, 0),
                                glm::vec3(0, -1, 0), glm::vec3(0, 0, 1), glm::vec3(0, 0, -1)}) {
        const glm::vec3 p = project_to_pixel(view, centre + radius * d);
        EXPECT_GE(p.x, 0);
        EXPECT_LE(p.x, viewport.x);
        EXPECT_GE(p.y, 0);
        EXPECT_LE(p.y, viewport.y);
        EXPECT_GT(p.z, 0);
        EXPECT_LT(p.z, 1);
      }
      const glm::vec3 c = project_to_pixel(view, centre);
      EXPECT_NEAR(c.x, viewport.x / 2.0f, 0.5f);
      EXPECT_NEAR(c.y, viewport.y / 2.0f, 0.5f);
    }
  }
}

TEST(EngineCamera, OrbitKeepsDistancePanFollowsCursorZoomScales) {
  OrbitCamera camera;
  camera.frame({0, 0, 0}, 1.0f, 1.0f);
  const float d = camera.distance;
  camera.orbit(0.7f, 0.3f);
  EXPECT_NEAR(glm::length(camera.eye() - camera.target), d, 1e-4f);
  camera.orbit(0.0f, 10.0f);
  EXPECT_LT(camera.pitch, glm::radians(90.0f));  // never flips over the pole

  const glm::ivec2 viewport(300, 200);
  // A point at the target's depth moves with the cursor.
  const glm::vec3 anchor = camera.target;
  const glm::vec3 before = project_to_pixel(camera.view(viewport), anchor);
  camera.pan({25.0f, -10.0f}, viewport);
  const glm::vec3 after = project_to_pixel(camera.view(viewport), anchor);
  EXPECT_NEAR(after.x - before.x, 25.0f, 0.5f);
  EXPECT_NEAR(after.y - before.y, -10.0f, 0.5f);

  camera.zoom(0.5f);
  EXPECT_NEAR(camera.distance, d * 0.5f, 1e-4f);
}

TEST(EngineCamera, ClickOnAJointPicksItAndTheNearestWins) {
  OrbitCamera camera;
  camera.frame({0, 0, 0}, 1.0f, 4.0f / 3.0f);
  const glm::ivec2 viewport(640, 480);
  const ViewParams view = camera.view(viewport);
  const std::vector<glm::vec3> joints = {{0, 0, 0}, {0.5f, 0.3f, 0}, {-0.4f, -0.2f, 0.3f}};
  const std::vector<float> radii = {0.05f};
  for (int j = 0; j < 3; ++j) {
    const glm::vec3 pixel = project_to_pixel(view, joints[j]);
    EXPECT_EQ(pick_sphere(camera.ray(pixel, viewport), joints, radii), j);
  }
  EXPECT_EQ(pick_sphere(camera.ray({5, 5}, viewport), joints, radii), -1);
  // Two joints on one ray: the one nearer the eye is picked.
  const glm::vec3 toward = glm::normalize(camera.eye() - camera.target);
  const std::vector<glm::vec3> stacked = {{0, 0, 0}, toward * 0.5f};
  const glm::vec3 pixel = project_to_pixel(view, {0, 0, 0});
  EXPECT_EQ(pick_sphere(camera.ray(pixel, viewport), stacked, radii), 1);
}

TEST(EngineGeometry, BoundsAndAreaWeightedNormals) {
  const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 2};
  const std::vector<uint32_t> triangles = {0, 1, 2};
  const Bounds b = bounds_of(positions);
  EXPECT_EQ(b.min, glm::vec3(0, 0, 0));
  EXPECT_EQ(b.max, glm::vec3(1, 1, 2));
  const auto n = vertex_normals(positions, triangles);
  EXPECT_FLOAT_EQ(n[2], 1.0f);  // +z for a counter-clockwise triangle in the xy plane
  EXPECT_FLOAT_EQ(n[9] + n[10] + n[11], 0.0f);  // a vertex in no triangle
  const Bounds moved = transformed(b, glm::translate(glm::mat4(1.0f), glm::vec3(1, 0, 0)));
  EXPECT_EQ(moved.min, glm::vec3(1, 0, 0));
}

TEST(EngineGeometry, OnlyClosedConsistentSurfacesHideASide) {
  // A tetrahedron, outward oriented.
  const std::vector<float> p = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<uint32_t> outward = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  EXPECT_EQ(hidden_side(p, outward), HiddenSide::Back);
  std::vector<uint32_t> inward = outward;
  for (size_t f = 0; f < inward.size(); f += 3) std::swap(inward[f + 1], inward[f + 2]);
  EXPECT_EQ(hidden_side(p, inward), HiddenSide::Front);
  // One face flipped: inconsistent; one face missing: open; a point set: nothing to hide.
  std::vector<uint32_t> flipped = outward;
  std::swap(flipped[1], flipped[2]);
  EXPECT_EQ(hidden_side(p, flipped), HiddenSide::None);
  EXPECT_EQ(hidden_side(p, std::span(outward).first(9)), HiddenSide::None);
  EXPECT_EQ(hidden_side(p, {}), HiddenSide::None);
  // A face used twice (a closed-looking but non-manifold surface) is not trusted either.
  std::vector<uint32_t> doubled = outward;
  doubled.insert(doubled.end(), outward.begin(), outward.end());
  EXPECT_EQ(hidden_side(p, doubled), HiddenSide::None);
}

TEST(EngineColormap, ViridisEndpointsAndMonotoneLightness) {
  const glm::vec3 low = sample_colormap(Colormap::Viridis, 0.0f);
  const glm::vec3 high = sample_colormap(Colormap::Viridis, 1.0f);
  EXPECT_NEAR(low.r, 0x44 / 255.0f, 1e-3f);
  EXPECT_NEAR(high.g, 0xe7 / 255.0f, 1e-3f);
  float previous = -1.0f;
  for (int i = 0; i <= 32; ++i) {
    const glm::vec3 c = sample_colormap(Colormap::Viridis, i / 32.0f);
    const float lightness = 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
    EXPECT_GT(lightness, previous);
    previous = lightness;
  }
  // Out of range and NaN clamp instead of reading outside the table.
  EXPECT_EQ(sample_colormap(Colormap::Viridis, -3.0f), low);
  EXPECT_EQ(sample_colormap(Colormap::Viridis, 7.0f), high);
  EXPECT_EQ(sample_colormap(Colormap::Viridis, std::nanf("")), low);
  const glm::vec3 middle = sample_colormap(Colormap::Diverging, 0.5f);
  EXPECT_NEAR(middle.r, middle.b, 1e-3f);
}

}  // namespace
}  // namespace bsc::engine
