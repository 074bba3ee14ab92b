#version 330 core
// Triangle meshes, optionally skinned on the GPU by linear blend skinning: each vertex has
// four (joint, weight) influences; the skinning matrices live in a buffer texture, three
// RGBA32F texels (the rows of a 3x4 matrix) per joint, so any number of joints fits.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
layout(location = 3) in float a_scalar;
layout(location = 4) in ivec4 a_joints;
layout(location = 5) in vec4 a_weights;

uniform mat4 u_model;
uniform mat4 u_view_projection;
uniform int u_skinned;
uniform samplerBuffer u_bones;

out vec3 v_world_position;
out vec3 v_world_normal;
out vec3 v_color;
out float v_scalar;

mat4 bone_matrix(int joint) {
  int base = 3 * joint;
  vec4 row0 = texelFetch(u_bones, base);
  vec4 row1 = texelFetch(u_bones, base + 1);
  vec4 row2 = texelFetch(u_bones, base + 2);
  return transpose(mat4(row0, row1, row2, vec4(0.0, 0.0, 0.0, 1.0)));
}

void main() {
  vec4 position = vec4(a_position, 1.0);
  vec3 normal = a_normal;
  if (u_skinned != 0) {
    mat4 skin = a_weights.x * bone_matrix(a_joints.x) + a_weights.y * bone_matrix(a_joints.y) +
                a_weights.z * bone_matrix(a_joints.z) + a_weights.w * bone_matrix(a_joints.w);
    position = vec4((skin * position).xyz, 1.0);
    normal = mat3(skin) * normal;
  }
  vec4 world = u_model * position;
  v_world_position = world.xyz;
  v_world_normal = mat3(u_model) * normal;
  v_color = a_color;
  v_scalar = a_scalar;
  gl_Position = u_view_projection * world;
}
