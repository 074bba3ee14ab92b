#version 330 core
// Many copies of one unit shape (a sphere for joints and base points, a cylinder for
// bones), each with its own model matrix and colour; shaded by mesh.frag.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 6) in vec4 a_model_column0;
layout(location = 7) in vec4 a_model_column1;
layout(location = 8) in vec4 a_model_column2;
layout(location = 9) in vec4 a_model_column3;
layout(location = 10) in vec3 a_instance_color;

uniform mat4 u_view_projection;

out vec3 v_world_position;
out vec3 v_world_normal;
out vec3 v_color;
out float v_scalar;

void main() {
  mat4 model = mat4(a_model_column0, a_model_column1, a_model_column2, a_model_column3);
  vec4 world = model * vec4(a_position, 1.0);
  v_world_position = world.xyz;
  v_world_normal = transpose(inverse(mat3(model))) * a_normal;
  v_color = a_instance_color;
  v_scalar = 0.0;
  gl_Position = u_view_projection * world;
}
