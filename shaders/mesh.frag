#version 330 core
// Two-sided Phong shading (a head light, a key light, a sky/ground ambient and a rim)
// of a uniform colour, per-vertex colours or a scalar field through a colour map.
in vec3 v_world_position;
in vec3 v_world_normal;
in vec3 v_color;
in float v_scalar;

uniform int u_color_source;  // 0: u_color, 1: per-vertex colour, 2: scalar through u_colormap
uniform vec3 u_color;
uniform sampler2D u_colormap;
uniform vec2 u_scalar_range;
uniform int u_lit;
uniform vec3 u_eye;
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
  vec3 to_eye = normalize(u_eye - v_world_position);
  vec3 key = normalize(to_eye + vec3(0.35, 0.6, 0.2));
  float head = max(dot(n, to_eye), 0.0);
  float diffuse = 0.55 * head + 0.3 * max(dot(n, key), 0.0);
  float ambient = mix(0.12, 0.22, 0.5 + 0.5 * n.y);
  float specular = 0.25 * pow(max(dot(n, normalize(key + to_eye)), 0.0), 48.0);
  float rim = 0.18 * pow(1.0 - head, 3.0);
  vec3 color = base * (ambient + diffuse) + vec3(specular + rim);
  frag_color = vec4(color, u_opacity);
}
