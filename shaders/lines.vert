#version 330 core
// Coloured line segments (ground grid, links), unlit.
layout(location = 0) in vec3 a_position;
layout(location = 2) in vec4 a_color;

uniform mat4 u_view_projection;

out vec4 v_color;

void main() {
  gl_Position = u_view_projection * vec4(a_position, 1.0);
  v_color = a_color;
}
