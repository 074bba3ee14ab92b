// Headless rendering of known scenes: the colours at the pixels where geometry projects.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "geometry.h"
#include "headless_context.h"
#include "render_target.h"
#include "renderer.h"
#include "test_support.h"

namespace bsc::engine {
namespace {

constexpr int kSize = 96;

using Rgb = std::array<int, 3>;
Rgb rgb_at(const Image& image, const glm::vec3& pixel) {
  const auto p = image.pixel(static_cast<int>(pixel.x), static_cast<int>(pixel.y));
  return {p[0], p[1], p[2]};
}
Rgb to_rgb8(const glm::vec3& c) {
  return {static_cast<int>(std::lround(c.r * 255)), static_cast<int>(std::lround(c.g * 255)),
          static_cast<int>(std::lround(c.b * 255))};
}
void expect_near(const Rgb& actual, const Rgb& expected, int tolerance, const char* what) {
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(actual[k], expected[k], tolerance)
        << what << ": got (" << actual[0] << "," << actual[1] << "," << actual[2] << ") expected ("
        << expected[0] << "," << expected[1] << "," << expected[2] << ")";
}

// Flat arrays of a test shape.
struct Arrays {
  std::vector<float> positions;
  std::vector<uint32_t> triangles;
};
Arrays arrays_of(const Mesh& mesh) {
  Arrays a;
  for (int i = 0; i < mesh.num_vertices(); ++i)
    for (int k = 0; k < 3; ++k) a.positions.push_back(static_cast<float>(mesh.V(i, k)));
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) a.triangles.push_back(static_cast<uint32_t>(mesh.F(f, k)));
  return a;
}

const Background kPlain{{0.1f, 0.2f, 0.3f}, {0.1f, 0.2f, 0.3f}};
const Rgb kBackground = to_rgb8(kPlain.top);

class EngineRender : public ::testing::TestWithParam<HeadlessApi> {
 protected:
  void SetUp() override {
    try {
      context_ = create_headless_context(GetParam());
    } catch (const GlError& e) {
      if (GetParam() == HeadlessApi::Auto) FAIL() << e.what();
      GTEST_SKIP() << "this headless API is unavailable here: " << e.what();
    }
    renderer_ = std::make_unique<Renderer>();
    target_ = std::make_unique<RenderTarget>(kSize, kSize);
    camera_.yaw = 0.0f;  // looking down -z
    camera_.pitch = 0.0f;
    camera_.frame({0, 0, 0}, 1.0f, 1.0f);
    view_ = camera_.view({kSize, kSize});
  }

  Image render(const std::function<void()>& draw) {
    target_->bind();
    renderer_->begin_frame(view_, kPlain);
    draw();
    return target_->read();
  }

  std::unique_ptr<HeadlessContext> context_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<RenderTarget> target_;
  OrbitCamera camera_;
  ViewParams view_;
};

TEST_P(EngineRender, BackgroundAndFlatMeshColourWhereTheMeshProjects) {
  const Arrays sphere = arrays_of(test::icosphere(3, 0.5));
  GpuMesh mesh;
  mesh.set_geometry(sphere.positions, sphere.triangles);
  MeshStyle style;
  style.lit = false;
  style.color = {0.9f, 0.1f, 0.2f};
  style.model = glm::translate(glm::mat4(1.0f), glm::vec3(0.3f, 0.0f, 0.0f));
  const Image image = render([&] { renderer_->draw_mesh(mesh, style); });
  expect_near(rgb_at(image, {2, 2, 0}), kBackground, 1, "corner");
  expect_near(rgb_at(image, project_to_pixel(view_, {0.3f, 0.0f, 0.0f})), to_rgb8(style.color), 1,
              "sphere centre");
  // Left of the shifted sphere's rim: background again.
  expect_near(rgb_at(image, project_to_pixel(view_, {-0.35f, 0.0f, 0.0f})), kBackground, 1,
              "left of the sphere");
}

TEST_P(EngineRender, LitMeshIsShadedBrighterFacingTheViewer) {
  const Arrays sphere = arrays_of(test::icosphere(3, 0.6));
  GpuMesh mesh;
  mesh.set_geometry(sphere.positions, sphere.triangles);
  MeshStyle style;
  style.color = {0.5f, 0.5f, 0.5f};
  const Image image = render([&] { renderer_->draw_mesh(mesh, style); });
  const Rgb centre = rgb_at(image, project_to_pixel(view_, {0, 0, 0.6f}));
  const Rgb rim = rgb_at(image, project_to_pixel(view_, {0.0f, -0.57f, 0.15f}));
  EXPECT_GT(centre[0], 90);
  EXPECT_LT(centre[0], 250);
  EXPECT_NE(rim, kBackground);
  EXPECT_GT(centre[0] + centre[1] + centre[2], rim[0] + rim[1] + rim[2]);
}

TEST_P(EngineRender, MeshBackFacesAreShadedToo) {
  // An inward-oriented sphere must look like an outward one (two-sided lighting).
  Mesh inward = test::icosphere(3, 0.6);
  inward.F.col(1).swap(inward.F.col(2));
  const Arrays out_arrays = arrays_of(test::icosphere(3, 0.6)), in_arrays = arrays_of(inward);
  GpuMesh outward_mesh, inward_mesh;
  outward_mesh.set_geometry(out_arrays.positions, out_arrays.triangles);
  inward_mesh.set_geometry(in_arrays.positions, in_arrays.triangles);
  MeshStyle style;
  const glm::vec3 probe = project_to_pixel(view_, {0.2f, 0.2f, 0.53f});
  const Rgb a = rgb_at(render([&] { renderer_->draw_mesh(outward_mesh, style); }), probe);
  const Rgb b = rgb_at(render([&] { renderer_->draw_mesh(inward_mesh, style); }), probe);
  expect_near(a, b, 2, "inward vs outward");
}

TEST_P(EngineRender, JointsAndBonesAreDrawnOnTopOfTheSurface) {
  // A synthetic skeleton inside a closed sphere: visible through it in the overlay pass.
  const Arrays sphere = arrays_of(test::icosphere(3, 0.8));
  GpuMesh mesh;
  mesh.set_geometry(sphere.positions, sphere.triangles);
  MeshStyle style;
  style.lit = false;
  style.color = {0.2f, 0.3f, 0.9f};
  const std::vector<glm::vec3> joints = {{0, -0.5f, 0}, {0, 0, 0}, {0.5f, 0.2f, 0}};
  const std::vector<int> parents = {-1, 0, 1};
  SkeletonStyle skeleton_style;
  skeleton_style.joint_radius = 0.06f;
  skeleton_style.bone_radius = 0.025f;
  skeleton_style.selected = 2;
  std::vector<SphereInstance> spheres;
  std::vector<CylinderInstance> cylinders;
  append_skeleton(joints, parents, skeleton_style, spheres, cylinders);
  ASSERT_EQ(spheres.size(), 3u);
  ASSERT_EQ(cylinders.size(), 2u);

  const Image hidden = render([&] {
    renderer_->draw_mesh(mesh, style);
    renderer_->draw_cylinders(cylinders);
    renderer_->draw_spheres(spheres);
  });
  const Image on_top = render([&] {
    renderer_->draw_mesh(mesh, style);
    renderer_->begin_overlay();
    renderer_->draw_cylinders(cylinders);
    renderer_->draw_spheres(spheres);
  });
  const glm::vec3 joint_pixel = project_to_pixel(view_, joints[0]);
  const glm::vec3 selected_pixel = project_to_pixel(view_, joints[2]);
  const glm::vec3 bone_pixel = project_to_pixel(view_, (joints[0] + joints[1]) * 0.5f);
  const Rgb mesh_rgb = to_rgb8(style.color);
  // Depth-tested: the sphere hides the skeleton.
  expect_near(rgb_at(hidden, joint_pixel), mesh_rgb, 1, "hidden joint");
  expect_near(rgb_at(hidden, bone_pixel), mesh_rgb, 1, "hidden bone");
  // Overlay: joint orange (red strongest, blue weakest), bone pale yellow, selection cyan.
  const Rgb joint = rgb_at(on_top, joint_pixel);
  EXPECT_GT(joint[0], joint[1]);
  EXPECT_GT(joint[1], joint[2]);
  EXPECT_GT(joint[0], 150);
  const Rgb bone = rgb_at(on_top, bone_pixel);
  EXPECT_GT(bone[0], 120);
  EXPECT_GT(bone[1], 100);
  EXPECT_LT(bone[2], bone[1]);
  const Rgb selected = rgb_at(on_top, selected_pixel);
  EXPECT_GT(selected[2], selected[0] + 60);
  EXPECT_GT(selected[1], selected[0] + 60);
  // Away from the skeleton the overlay leaves the mesh alone.
  expect_near(rgb_at(on_top, project_to_pixel(view_, {-0.5f, 0.4f, 0.0f})), mesh_rgb, 1, "mesh");
}

TEST_P(EngineRender, ScalarFieldFollowsTheColormap) {
  // A flat quad facing the camera with scalar = x in [-1, 1].
  const std::vector<float> positions = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  const std::vector<uint32_t> triangles = {0, 1, 2, 0, 2, 3};
  const std::vector<float> scalars = {-1, 1, 1, -1};
  GpuMesh mesh;
  mesh.set_geometry(positions, triangles);
  mesh.set_scalars(scalars);
  MeshStyle style;
  style.lit = false;
  style.color_source = ColorSource::Scalar;
  style.scalar = {Colormap::Viridis, -1.0f, 1.0f};
  camera_.frame({0, 0, 0}, 0.5f, 1.0f);  // the quad fills the view
  view_ = camera_.view({kSize, kSize});
  const Image image = render([&] { renderer_->draw_mesh(mesh, style); });
  for (float x : {-0.5f, 0.0f, 0.5f}) {
    const float t = (x + 1.0f) / 2.0f;
    expect_near(rgb_at(image, project_to_pixel(view_, {x, 0.0f, 0.0f})),
                to_rgb8(sample_colormap(Colormap::Viridis, t)), 4, "viridis");
  }
}

TEST_P(EngineRender, PerVertexColoursAndPointSplats) {
  const std::vector<float> points = {-0.5f, 0, 0, 0.5f, 0, 0};
  const std::vector<float> colors = {1, 0, 0, 0, 1, 0};
  GpuMesh cloud;
  cloud.set_geometry(points, {});
  cloud.set_colors(colors);
  PointStyle style;
  style.radius = 0.08f;
  style.color_source = ColorSource::PerVertex;
  const Image image = render([&] { renderer_->draw_points(cloud, style); });
  const Rgb left = rgb_at(image, project_to_pixel(view_, {-0.5f, 0, 0}));
  const Rgb right = rgb_at(image, project_to_pixel(view_, {0.5f, 0, 0}));
  EXPECT_GT(left[0], 150);
  EXPECT_LT(left[1], 30);
  EXPECT_GT(right[1], 150);
  EXPECT_LT(right[0], 30);
  expect_near(rgb_at(image, project_to_pixel(view_, {0, 0, 0})), kBackground, 1, "between splats");
}

TEST_P(EngineRender, WireframeDrawsEdgesOnly) {
  const std::vector<float> positions = {-0.8f, -0.8f, 0, 0.8f, -0.8f, 0, 0, 0.8f, 0};
  const std::vector<uint32_t> triangles = {0, 1, 2};
  GpuMesh mesh;
  mesh.set_geometry(positions, triangles);
  MeshStyle style;
  style.surface = false;
  style.wireframe = true;
  style.wire_color = {1, 1, 0, 1};
  const Image image = render([&] { renderer_->draw_mesh(mesh, style); });
  expect_near(rgb_at(image, project_to_pixel(view_, {0, -0.2f, 0})), kBackground, 1, "interior");
  int yellow = 0;
  const glm::vec3 edge = project_to_pixel(view_, {0, -0.8f, 0});
  for (int dy = -2; dy <= 2; ++dy) {
    const Rgb p = rgb_at(image, edge + glm::vec3(0, dy, 0));
    if (p[0] > 200 && p[1] > 200 && p[2] < 60) ++yellow;
  }
  EXPECT_GE(yellow, 1);
}

TEST_P(EngineRender, MultisampledTargetResolvesOnRead) {
  RenderTarget msaa(kSize, kSize, 4);
  const Arrays sphere = arrays_of(test::icosphere(2, 0.5));
  GpuMesh mesh;
  mesh.set_geometry(sphere.positions, sphere.triangles);
  MeshStyle style;
  style.lit = false;
  style.color = {0, 1, 0};
  msaa.bind();
  renderer_->begin_frame(view_, kPlain);
  renderer_->draw_mesh(mesh, style);
  const Image image = msaa.read();
  ASSERT_EQ(image.width, kSize);
  expect_near(rgb_at(image, {kSize / 2.0f, kSize / 2.0f, 0}), {0, 255, 0}, 1, "centre");
  expect_near(rgb_at(image, {1, 1, 0}), kBackground, 1, "corner");
}

INSTANTIATE_TEST_SUITE_P(Apis, EngineRender,
                         ::testing::Values(HeadlessApi::Auto, HeadlessApi::Egl,
                                           HeadlessApi::OSMesa),
                         [](const auto& info) {
                           switch (info.param) {
                             case HeadlessApi::Egl:
                               return std::string("Egl");
                             case HeadlessApi::OSMesa:
                               return std::string("OSMesa");
                             default:
                               return std::string("Auto");
                           }
                         });

TEST(EngineContext, ParsesApiNames) {
  EXPECT_EQ(parse_headless_api("egl"), HeadlessApi::Egl);
  EXPECT_EQ(parse_headless_api("osmesa"), HeadlessApi::OSMesa);
  EXPECT_EQ(parse_headless_api("auto"), HeadlessApi::Auto);
  EXPECT_THROW(parse_headless_api("vulkan"), std::invalid_argument);
}

}  // namespace
}  // namespace bsc::engine
