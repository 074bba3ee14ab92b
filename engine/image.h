#pragma once
// Frame capture: pixels read back from the GPU, encoded as PNG.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace bsc::engine {

// RGBA8, rows top first.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;
  std::array<uint8_t, 4> pixel(int x, int y) const;
};

// Reads a rectangle of the framebuffer bound for reading (what was just drawn); flips GL's
// bottom-up rows so row 0 is the top.
Image read_pixels(int width, int height);

// PNG file contents (stb_image_write).
std::string encode_png(const Image& image);
// Decodes PNG (or any stb_image format) bytes; an empty image when they are not an image.
Image decode_image(const std::string& bytes);

}  // namespace bsc::engine
