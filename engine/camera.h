#pragma once
// An orbit camera (y up) that frames a bounding sphere, with orbit, pan and zoom, and rays
// through pixels for picking.
#include <glm/glm.hpp>
#include <span>

namespace bsc::engine {

struct ViewParams {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
  glm::vec3 eye{0.0f};
  glm::ivec2 viewport{1, 1};  // pixels
  glm::mat4 view_projection() const { return projection * view; }
};

struct Ray {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};  // unit
};

class OrbitCamera {
 public:
  glm::vec3 target{0.0f};
  float distance = 3.0f;
  float yaw = 0.5f;     // radians about +y
  float pitch = 0.25f;  // radians above the horizon, kept inside (-pi/2, pi/2)
  float fov_y = glm::radians(40.0f);
  float scene_radius = 1.0f;  // sets the near and far planes
  // Moves the image in normalised device coordinates (x right, y up): centres the scene in
  // the part of the viewport that panels leave free.
  glm::vec2 lens_shift{0.0f};

  // Looks at the sphere from the current direction, from far enough that it fits the
  // narrower of the two fields of view of a viewport with this aspect (width / height), or
  // of the share `region` of it (fractions of its width and height).
  void frame(const glm::vec3& center, float radius, float aspect, const glm::vec2& region = {1, 1});
  void orbit(float delta_yaw, float delta_pitch);
  // Moves the target so the scene follows a cursor moved by `pixels` (x right, y down).
  void pan(const glm::vec2& pixels, const glm::ivec2& viewport);
  // Multiplies the distance by `factor` (< 1 moves closer).
  void zoom(float factor);

  glm::vec3 eye() const;
  ViewParams view(const glm::ivec2& viewport) const;
  // The ray from the eye through a pixel (window coordinates, origin top left).
  Ray ray(const glm::vec2& pixel, const glm::ivec2& viewport) const;
};

// Window pixel (origin top left) where a world point projects; z is its depth in [0, 1].
glm::vec3 project_to_pixel(const ViewParams& view, const glm::vec3& world);

// The nearest sphere the ray enters (index into centers), or -1.
int pick_sphere(const Ray& ray, std::span<const glm::vec3> centers, std::span<const float> radii);

}  // namespace bsc::engine
