#include "colormap.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace bsc::engine {
namespace {

using Stops = std::span<const glm::vec3>;

constexpr glm::vec3 rgb(unsigned hex) {
  return {((hex >> 16) & 255) / 255.0f, ((hex >> 8) & 255) / 255.0f, (hex & 255) / 255.0f};
}

// Viridis at t = 0, 1/8, ..., 1 (its published 9-step samples).
constexpr std::array<glm::vec3, 9> kViridis = {rgb(0x440154), rgb(0x472d7b), rgb(0x3b528b),
                                               rgb(0x2c728e), rgb(0x21918c), rgb(0x28ae80),
                                               rgb(0x5ec962), rgb(0xaddc30), rgb(0xfde725)};
// Blue through light grey to red, equal lightness at equal distance from the middle.
constexpr std::array<glm::vec3, 5> kDiverging = {rgb(0x3b4cc0), rgb(0x8db0fe), rgb(0xdddddd),
                                                 rgb(0xf49a7b), rgb(0xb40426)};

glm::vec3 interpolate(Stops stops, float t) {
  if (!(t >= 0.0f)) t = 0.0f;  // NaN too
  t = std::min(t, 1.0f) * static_cast<float>(stops.size() - 1);
  const size_t i = std::min(static_cast<size_t>(t), stops.size() - 2);
  const float f = t - static_cast<float>(i);
  return stops[i] * (1.0f - f) + stops[i + 1] * f;
}

constexpr std::array<Colormap, 2> kAll = {Colormap::Viridis, Colormap::Diverging};

}  // namespace

glm::vec3 sample_colormap(Colormap map, float t) {
  switch (map) {
    case Colormap::Diverging:
      return interpolate(kDiverging, t);
    case Colormap::Viridis:
      break;
  }
  return interpolate(kViridis, t);
}

const char* colormap_name(Colormap map) {
  return map == Colormap::Diverging ? "diverging" : "viridis";
}

std::span<const Colormap> all_colormaps() { return kAll; }

}  // namespace bsc::engine
