#version 330 core
// Screen-space rectangles (panel backgrounds) in pixels, origin top left.
layout(location = 0) in vec2 a_pixel;
layout(location = 2) in vec4 a_color;

uniform vec2 u_viewport;

out vec4 v_color;

void main() {
  gl_Position = vec4(a_pixel.x / u_viewport.x * 2.0 - 1.0, 1.0 - a_pixel.y / u_viewport.y * 2.0, 0.0, 1.0);
  v_color = a_color;
}
