#include "geometry.h"

#include <algorithm>

namespace bsc::engine {

void Bounds::add(const glm::vec3& p) {
  if (empty) {
    min = max = p;
    empty = false;
  } else {
    min = glm::min(min, p);
    max = glm::max(max, p);
  }
}

void Bounds::add(const Bounds& other) {
  if (other.empty) return;
  add(other.min);
  add(other.max);
}

Bounds bounds_of(std::span<const float> positions) {
  Bounds b;
  for (size_t i = 0; i + 2 < positions.size(); i += 3)
    b.add({positions[i], positions[i + 1], positions[i + 2]});
  return b;
}

Bounds transformed(const Bounds& bounds, const glm::mat4& model) {
  Bounds out;
  if (bounds.empty) return out;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::vec3 p((corner & 1) ? bounds.max.x : bounds.min.x,
                      (corner & 2) ? bounds.max.y : bounds.min.y,
                      (corner & 4) ? bounds.max.z : bounds.min.z);
    out.add(glm::vec3(model * glm::vec4(p, 1.0f)));
  }
  return out;
}

std::vector<float> vertex_normals(std::span<const float> positions,
                                  std::span<const uint32_t> triangles) {
  std::vector<float> normals(positions.size(), 0.0f);
  const size_t n = positions.size() / 3;
  auto at = [&](uint32_t v) {
    return glm::vec3(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
  };
  for (size_t f = 0; f + 2 < triangles.size(); f += 3) {
    const uint32_t a = triangles[f], b = triangles[f + 1], c = triangles[f + 2];
    if (a >= n || b >= n || c >= n) continue;
    // The cross product's length is twice the area: summing it weights by area.
    const glm::vec3 face = glm::cross(at(b) - at(a), at(c) - at(a));
    for (uint32_t v : {a, b, c})
      for (int k = 0; k < 3; ++k) normals[3 * v + k] += face[k];
  }
  for (size_t v = 0; v < n; ++v) {
    glm::vec3 normal(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]);
    const float length = glm::length(normal);
    normal = length > 0.0f ? normal / length : glm::vec3(0.0f);
    for (int k = 0; k < 3; ++k) normals[3 * v + k] = normal[k];
  }
  return normals;
}

HiddenSide hidden_side(std::span<const float> positions, std::span<const uint32_t> triangles) {
  if (triangles.empty()) return HiddenSide::None;
  // Closed and consistently oriented: the directed edges (a, b) are exactly the reversed
  // directed edges (b, a), each once.
  std::vector<uint64_t> forward, backward;
  forward.reserve(triangles.size());
  backward.reserve(triangles.size());
  for (size_t f = 0; f + 2 < triangles.size(); f += 3)
    for (int k = 0; k < 3; ++k) {
      const uint64_t a = triangles[f + k], b = triangles[f + (k + 1) % 3];
      forward.push_back(a << 32 | b);
      backward.push_back(b << 32 | a);
    }
  std::sort(forward.begin(), forward.end());
  if (std::adjacent_find(forward.begin(), forward.end()) != forward.end()) return HiddenSide::None;
  std::sort(backward.begin(), backward.end());
  if (forward != backward) return HiddenSide::None;
  // Orientation from the signed volume (divergence theorem).
  double volume = 0;
  auto at = [&](uint32_t v) {
    return glm::dvec3(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
  };
  for (size_t f = 0; f + 2 < triangles.size(); f += 3)
    volume += glm::dot(at(triangles[f]), glm::cross(at(triangles[f + 1]), at(triangles[f + 2])));
  if (volume > 0) return HiddenSide::Back;
  if (volume < 0) return HiddenSide::Front;
  return HiddenSide::None;
}

}  // namespace bsc::engine
