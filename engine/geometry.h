#pragma once
// Plain-array geometry helpers: bounds and vertex normals of flat float arrays
// (3 per vertex) and triangle index arrays (3 per face).
#include <cstdint>
#include <glm/glm.hpp>
#include <span>
#include <vector>

namespace bsc::engine {

struct Bounds {
  glm::vec3 min{0.0f};
  glm::vec3 max{0.0f};
  bool empty = true;
  glm::vec3 center() const { return (min + max) * 0.5f; }
  float radius() const {
    return empty ? 0.0f : glm::length(max - min) * 0.5f;
  }  // of the box's sphere
  void add(const glm::vec3& p);
  void add(const Bounds& other);
};

Bounds bounds_of(std::span<const float> positions);
// Bounds of the positions moved by `model`.
Bounds transformed(const Bounds& bounds, const glm::mat4& model);

// Area-weighted unit vertex normals (zero for vertices in no triangle).
std::vector<float> vertex_normals(std::span<const float> positions,
                                  std::span<const uint32_t> triangles);

// Which side of a triangle mesh's faces can never be seen, for back-face culling: a closed
// surface whose faces agree on orientation (every edge used once each way) hides the back
// of its faces when outward oriented, the front when inward. Otherwise none (open surfaces
// and point sets are seen from both sides).
enum class HiddenSide { None, Back, Front };
HiddenSide hidden_side(std::span<const float> positions, std::span<const uint32_t> triangles);

}  // namespace bsc::engine
