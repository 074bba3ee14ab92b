#version 330 core
// Point sets as screen-facing splats whose size follows a world-space radius.
layout(location = 0) in vec3 a_position;
layout(location = 2) in vec3 a_color;
layout(location = 3) in float a_scalar;

uniform mat4 u_model;
uniform mat4 u_view_projection;
uniform float u_radius;            // world units
uniform float u_pixels_per_unit;   // viewport height * projection[1][1] / 2

out vec3 v_color;
out float v_scalar;

void main() {
  gl_Position = u_view_projection * (u_model * vec4(a_position, 1.0));
  gl_PointSize = clamp(2.0 * u_radius * u_pixels_per_unit / gl_Position.w, 2.0, 64.0);
  v_color = a_color;
  v_scalar = a_scalar;
}
