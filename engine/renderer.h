#pragma once
// Draws plain data: shaded or wireframe meshes (optionally GPU-skinned), point splats,
// instanced spheres and cylinders (joints, bones, base points), line segments, scalar
// fields through colour maps, over a gradient background. One Renderer per context.
#include <glm/glm.hpp>
#include <memory>
#include <span>
#include <vector>

#include "bone_texture.h"
#include "camera.h"
#include "colormap.h"
#include "gpu_mesh.h"
#include "render_target.h"
#include "shader_program.h"

namespace bsc::engine {

struct Background {
  glm::vec3 top{0.23f, 0.25f, 0.29f};
  glm::vec3 bottom{0.08f, 0.085f, 0.10f};
};

enum class ColorSource { Uniform, PerVertex, Scalar };

struct ScalarStyle {
  Colormap colormap = Colormap::Viridis;
  float min = 0.0f;
  float max = 1.0f;
};

struct MeshStyle {
  glm::mat4 model{1.0f};
  bool surface = true;  // filled, shaded triangles
  bool lit = true;      // false: flat colour (exact, for masks and checks)
  ColorSource color_source = ColorSource::Uniform;  // falls back to Uniform when absent
  glm::vec3 color{0.72f, 0.74f, 0.78f};
  ScalarStyle scalar;
  float opacity = 1.0f;
  bool wireframe = false;  // edges over the surface (or alone when surface is false)
  glm::vec4 wire_color{0.02f, 0.02f, 0.03f, 0.55f};
  // Skin with these matrices when set and the mesh has influences within range.
  const BoneTexture* bones = nullptr;
};

struct PointStyle {
  glm::mat4 model{1.0f};
  float radius = 0.005f;  // world units
  ColorSource color_source = ColorSource::Uniform;
  glm::vec3 color{0.85f, 0.85f, 0.88f};
  ScalarStyle scalar;
};

struct SphereInstance {
  glm::vec3 center{0.0f};
  float radius = 0.01f;
  glm::vec3 color{1.0f};
};

struct CylinderInstance {
  glm::vec3 from{0.0f};
  glm::vec3 to{0.0f, 1.0f, 0.0f};
  float radius = 0.01f;
  glm::vec3 color{1.0f};
};

// A rectangle in window pixels (origin top left), e.g. behind a panel.
struct ScreenRect {
  glm::vec2 min{0.0f};
  glm::vec2 max{0.0f};
  glm::vec4 color{0.0f, 0.0f, 0.0f, 1.0f};
};

struct LineVertex {
  glm::vec3 position{0.0f};
  glm::vec4 color{1.0f};
};

class Renderer {
 public:
  // Compiles every shader; needs a current OpenGL 3.3 core context. Throws GlError.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Sets the viewport and the camera, clears colour and depth, draws the background.
  void begin_frame(const ViewParams& view, const Background& background);
  void draw_mesh(const GpuMesh& mesh, const MeshStyle& style);
  void draw_points(const GpuMesh& points, const PointStyle& style);
  void draw_spheres(std::span<const SphereInstance> spheres);
  void draw_cylinders(std::span<const CylinderInstance> cylinders);
  // Consecutive pairs of vertices are segments.
  void draw_lines(std::span<const LineVertex> segments);
  // Flat rectangles over the scene, untextured (cheap to fill in software: panel
  // backgrounds drawn here cost a fraction of textured ones).
  void draw_screen_rects(std::span<const ScreenRect> rects);
  // Starts a layer drawn over everything before it (until the next begin_frame), depth-
  // sorted within itself: a skeleton drawn after this is visible through the surface.
  void begin_overlay();

  // The skinned vertex positions exactly as shaders/mesh.vert computes them (transform
  // feedback, no rasterisation): 3 floats per vertex.
  std::vector<float> skinned_positions(const GpuMesh& mesh, const BoneTexture& bones);

 private:
  struct ShapeBatch;
  void set_color_uniforms(const ShaderProgram& program, ColorSource source, const glm::vec3& color,
                          const ScalarStyle& scalar);
  void draw_batch(ShapeBatch& batch, std::span<const glm::mat4> models,
                  std::span<const glm::vec3> colors);
  void set_light_uniforms(const ShaderProgram& program) const;

  ViewParams view_;
  ShaderProgram mesh_program_{"mesh.vert", "mesh.frag"};
  ShaderProgram points_program_{"points.vert", "points.frag"};
  ShaderProgram lines_program_{"lines.vert", "lines.frag"};
  ShaderProgram background_program_{"background.vert", "background.frag"};
  ShaderProgram screen_program_{"screen.vert", "lines.frag"};
  std::unique_ptr<ShaderProgram> feedback_program_;  // built on first use
  std::unique_ptr<RenderTarget> feedback_target_;
  std::unique_ptr<ShapeBatch> spheres_[3];  // coarse to fine, chosen by size on screen
  std::unique_ptr<ShapeBatch> cylinders_;
  std::vector<GlObject> colormap_textures_;
  GlObject empty_vao_{GlObjectKind::VertexArray};
  GlObject lines_vao_{GlObjectKind::VertexArray}, lines_buffer_{GlObjectKind::Buffer};
  GlObject screen_vao_{GlObjectKind::VertexArray}, screen_buffer_{GlObjectKind::Buffer};
};

// Joints as spheres and bones (joint to parent) as cylinders, from plain arrays. `selected`
// (-1: none) is drawn larger in `selected_color`.
struct SkeletonStyle {
  float joint_radius = 0.02f;
  float bone_radius = 0.008f;
  glm::vec3 joint_color{1.0f, 0.62f, 0.10f};
  glm::vec3 bone_color{0.95f, 0.85f, 0.55f};
  glm::vec3 selected_color{0.2f, 0.9f, 1.0f};
  int selected = -1;
};
void append_skeleton(std::span<const glm::vec3> joints, std::span<const int> parents,
                     const SkeletonStyle& style, std::vector<SphereInstance>& spheres,
                     std::vector<CylinderInstance>& cylinders);

}  // namespace bsc::engine
