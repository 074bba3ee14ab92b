#include "camera.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>

namespace bsc::engine {

void OrbitCamera::frame(const glm::vec3& center, float radius, float aspect,
                        const glm::vec2& region) {
  radius = radius > 0.0f ? radius : 1.0f;
  const float tan_y = std::tan(fov_y / 2.0f) * std::clamp(region.y, 0.05f, 1.0f);
  const float tan_x =
      std::tan(fov_y / 2.0f) * std::max(aspect, 1e-3f) * std::clamp(region.x, 0.05f, 1.0f);
  const float narrow_half = std::atan(std::min(tan_x, tan_y));
  target = center;
  scene_radius = radius;
  distance = radius / std::sin(narrow_half) * 1.05f;
}

void OrbitCamera::orbit(float delta_yaw, float delta_pitch) {
  yaw += delta_yaw;
  const float limit = glm::radians(89.0f);
  pitch = std::clamp(pitch + delta_pitch, -limit, limit);
}

void OrbitCamera::pan(const glm::vec2& pixels, const glm::ivec2& viewport) {
  const ViewParams v = view(viewport);
  const glm::vec3 right(v.view[0][0], v.view[1][0], v.view[2][0]);
  const glm::vec3 up(v.view[0][1], v.view[1][1], v.view[2][1]);
  const float units_per_pixel =
      2.0f * distance * std::tan(fov_y / 2.0f) / static_cast<float>(std::max(viewport.y, 1));
  target += (-pixels.x * right + pixels.y * up) * units_per_pixel;
}

void OrbitCamera::zoom(float factor) {
  if (factor > 0.0f)
    distance = std::clamp(distance * factor, 1e-4f * scene_radius, 1e3f * scene_radius);
}

glm::vec3 OrbitCamera::eye() const {
  const glm::vec3 direction(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                            std::cos(pitch) * std::cos(yaw));
  return target + distance * direction;
}

ViewParams OrbitCamera::view(const glm::ivec2& viewport) const {
  ViewParams v;
  v.viewport = glm::max(viewport, glm::ivec2(1));
  v.eye = eye();
  v.view = glm::lookAt(v.eye, target, glm::vec3(0.0f, 1.0f, 0.0f));
  const float aspect = static_cast<float>(v.viewport.x) / static_cast<float>(v.viewport.y);
  const float reach = std::max(scene_radius, 1e-6f);
  const float near_plane = std::max(distance - 4.0f * reach, distance * 0.01f);
  const float far_plane = distance + 4.0f * reach;
  v.projection = glm::translate(glm::mat4(1.0f), glm::vec3(lens_shift, 0.0f)) *
                 glm::perspective(fov_y, aspect, near_plane, far_plane);
  return v;
}

Ray OrbitCamera::ray(const glm::vec2& pixel, const glm::ivec2& viewport) const {
  const ViewParams v = view(viewport);
  const glm::vec2 ndc(2.0f * pixel.x / static_cast<float>(v.viewport.x) - 1.0f,
                      1.0f - 2.0f * pixel.y / static_cast<float>(v.viewport.y));
  const glm::mat4 inverse = glm::inverse(v.view_projection());
  glm::vec4 far_point = inverse * glm::vec4(ndc, 1.0f, 1.0f);
  far_point /= far_point.w;
  return {v.eye, glm::normalize(glm::vec3(far_point) - v.eye)};
}

glm::vec3 project_to_pixel(const ViewParams& view, const glm::vec3& world) {
  glm::vec4 clip = view.view_projection() * glm::vec4(world, 1.0f);
  const glm::vec3 ndc = glm::vec3(clip) / clip.w;
  return {(ndc.x * 0.5f + 0.5f) * static_cast<float>(view.viewport.x),
          (0.5f - ndc.y * 0.5f) * static_cast<float>(view.viewport.y), ndc.z * 0.5f + 0.5f};
}

int pick_sphere(const Ray& ray, std::span<const glm::vec3> centers, std::span<const float> radii) {
  int best = -1;
  float best_t = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < centers.size(); ++i) {
    const float r = i < radii.size() ? radii[i] : (radii.empty() ? 0.0f : radii.back());
    const glm::vec3 oc = ray.origin - centers[i];
    const float b = glm::dot(oc, ray.direction);
    const float c = glm::dot(oc, oc) - r * r;
    const float discriminant = b * b - c;
    if (discriminant < 0.0f) continue;
    const float root = std::sqrt(discriminant);
    float t = -b - root;
    if (t < 0.0f) t = -b + root;  // the ray starts inside the sphere
    if (t < 0.0f || t >= best_t) continue;
    best_t = t;
    best = static_cast<int>(i);
  }
  return best;
}

}  // namespace bsc::engine
