#pragma once
// Colour maps for scalar fields: viridis (sequential, perceptually uniform) and a
// blue-white-red diverging map.
#include <glm/vec3.hpp>
#include <span>

namespace bsc::engine {

enum class Colormap { Viridis, Diverging };

// Colour at t in [0, 1] (clamped), components in [0, 1].
glm::vec3 sample_colormap(Colormap map, float t);
const char* colormap_name(Colormap map);
std::span<const Colormap> all_colormaps();

}  // namespace bsc::engine
