#version 330 core
// Two-sided shading of a uniform colour, per-vertex colours or a scalar field through a
// colour map: a head light, a key light above the camera, a sky/ground ambient, a Blinn
// highlight and a rim. The lights are directions fixed to the camera (uniforms), which
// keeps the per-fragment work small for a software rasteriser.
in vec3 v_world_normal;
in vec3 v_color;
in float v_scalar;

uniform int u_color_source;  // 0: u_color, 1: per-vertex colour, 2: scalar through u_colormap
uniform vec3 u_color;
uniform sampler2D u_colormap;
uniform vec2 u_scalar_range;
uniform int u_lit;
uniform vec3 u_view_direction;  // unit, towards the camera
uniform vec3 u_key_direction;   // unit, towards the key light
uniform vec3 u_half_direction;  // unit, between the two
uniform float u_opacity;

out vec4 frag_color;

vec3 albedo() {
  if (u_color_source == 1) return v_color;
  if (u_color_source == 2) {
    float span = u_scalar_range.y - u_scalar_range.x;
    float t = span > 0.0 ? clamp((v_scalar - u_scalar_range.x) / span, 0.0, 1.0) : 0.5;
    return texture(u_colormap, vec2(t, 0.5)).rgb;
  }
  return u_color;
}

void main() {
  vec3 base = albedo();
  if (u_lit == 0) {
    frag_color = vec4(base, u_opacity);
    return;
  }
  vec3 n = normalize(v_world_normal);
  if (!gl_FrontFacing) n = -n;
  float head = max(dot(n, u_view_direction), 0.0);
  float diffuse = 0.55 * head + 0.3 * max(dot(n, u_key_direction), 0.0);
  float ambient = 0.17 + 0.05 * n.y;
  float s = max(dot(n, u_half_direction), 0.0);
  s *= s;
  s *= s;
  s *= s;
  s *= s;  // s^16
  float edge = 1.0 - head;
  float rim = 0.18 * edge * edge * edge;
  frag_color = vec4(base * (ambient + diffuse) + vec3(0.22 * s + rim), u_opacity);
}
