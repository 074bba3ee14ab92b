#version 330 core
// A splat: a disc shaded as the front of a small sphere.
in vec3 v_color;
in float v_scalar;

uniform int u_color_source;  // as mesh.frag
uniform vec3 u_color;
uniform sampler2D u_colormap;
uniform vec2 u_scalar_range;

out vec4 frag_color;

void main() {
  vec2 p = gl_PointCoord * 2.0 - 1.0;
  float r2 = dot(p, p);
  if (r2 > 1.0) discard;
  vec3 base = u_color;
  if (u_color_source == 1) base = v_color;
  if (u_color_source == 2) {
    float span = u_scalar_range.y - u_scalar_range.x;
    float t = span > 0.0 ? clamp((v_scalar - u_scalar_range.x) / span, 0.0, 1.0) : 0.5;
    base = texture(u_colormap, vec2(t, 0.5)).rgb;
  }
  vec3 n = vec3(p.x, -p.y, sqrt(1.0 - r2));
  float light = 0.25 + 0.75 * max(dot(n, normalize(vec3(-0.3, 0.5, 0.8))), 0.0);
  frag_color = vec4(base * light, 1.0);
}
