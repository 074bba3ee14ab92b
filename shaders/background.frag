#version 330 core
// Vertical gradient from u_bottom to u_top.
in vec2 v_uv;

uniform vec3 u_top;
uniform vec3 u_bottom;

out vec4 frag_color;

void main() { frag_color = vec4(mix(u_bottom, u_top, clamp(v_uv.y, 0.0, 1.0)), 1.0); }
