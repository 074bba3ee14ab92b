// Frame capture: rendered pixels survive PNG encoding and decoding unchanged.
#include <gtest/gtest.h>

#include "headless_context.h"
#include "image.h"
#include "render_target.h"
#include "renderer.h"

namespace bsc::engine {
namespace {

TEST(EngineCapture, RenderedFrameRoundTripsThroughPng) {
  auto context = create_headless_context();
  Renderer renderer;
  RenderTarget target(40, 30);
  target.bind();
  OrbitCamera camera;
  camera.frame({0, 0, 0}, 1.0f, 40.0f / 30.0f);
  renderer.begin_frame(camera.view({40, 30}), Background{{1, 0, 0}, {0, 0, 1}});
  const Image image = target.read();
  ASSERT_EQ(image.width, 40);
  ASSERT_EQ(image.height, 30);
  // Row 0 is the top: the gradient's top colour (red) is there, blue at the bottom.
  EXPECT_GT(image.pixel(20, 0)[0], 240);
  EXPECT_GT(image.pixel(20, 29)[2], 240);
  const std::string png = encode_png(image);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const Image decoded = decode_image(png);
  EXPECT_EQ(decoded.width, image.width);
  EXPECT_EQ(decoded.height, image.height);
  EXPECT_EQ(decoded.rgba, image.rgba);
  EXPECT_EQ(decode_image("not an image").width, 0);
}

}  // namespace
}  // namespace bsc::engine
