#include "renderer.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace bsc::engine {
namespace {

// The overlay owns the front sliver of the depth range: it is in front of everything drawn
// before and still depth-sorted within itself, without clearing the depth buffer (a
// full-screen clear in the middle of a frame is not free on a software rasteriser).
constexpr double kOverlayDepth = 1.0 / 64.0;
// Texture units fixed for every program.
constexpr int kColormapUnit = 1;
constexpr int kBonesUnit = 2;

// A unit shape as shared vertices (3 floats each) and triangles; normals follow from it.
struct ShapeGeometry {
  std::vector<float> vertices;
  std::vector<uint32_t> indices;
};

// Radius 1 about the origin: two poles and rings x segments vertices between, closed.
ShapeGeometry unit_sphere(int rings, int segments) {
  ShapeGeometry g;
  auto add = [&](const glm::vec3& p) { g.vertices.insert(g.vertices.end(), {p.x, p.y, p.z}); };
  add({0, 1, 0});
  for (int r = 1; r < rings; ++r) {
    const float theta = static_cast<float>(M_PI) * r / rings;
    for (int s = 0; s < segments; ++s) {
      const float phi = 2.0f * static_cast<float>(M_PI) * s / segments;
      add({std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)});
    }
  }
  add({0, -1, 0});
  const uint32_t south = static_cast<uint32_t>(g.vertices.size() / 3 - 1);
  auto ring = [&](int r, int s) {
    return static_cast<uint32_t>(1 + (r - 1) * segments + s % segments);
  };
  for (int s = 0; s < segments; ++s) {
    g.indices.insert(g.indices.end(), {0, ring(1, s + 1), ring(1, s)});
    g.indices.insert(g.indices.end(), {south, ring(rings - 1, s), ring(rings - 1, s + 1)});
    for (int r = 1; r + 1 < rings; ++r)
      g.indices.insert(g.indices.end(), {ring(r, s), ring(r, s + 1), ring(r + 1, s), ring(r, s + 1),
                                         ring(r + 1, s + 1), ring(r + 1, s)});
  }
  return g;
}

// The side of the cylinder of radius 1 from z = 0 to z = 1 (joints cover the open ends).
ShapeGeometry unit_cylinder(int segments) {
  ShapeGeometry g;
  for (int s = 0; s < segments; ++s) {
    const float phi = 2.0f * static_cast<float>(M_PI) * s / segments;
    g.vertices.insert(g.vertices.end(),
                      {std::cos(phi), std::sin(phi), 0.0f, std::cos(phi), std::sin(phi), 1.0f});
  }
  for (int s = 0; s < segments; ++s) {
    const uint32_t a = 2 * s, b = 2 * ((s + 1) % segments);
    g.indices.insert(g.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
  }
  return g;
}

}  // namespace

// Many copies of one unit shape (joints, bones, base points), expanded on the CPU into one
// mesh: llvmpipe runs its whole vertex pipeline once per instance of an instanced draw,
// which costs far more than transforming a few thousand vertices here.
struct Renderer::ShapeBatch {
  ShapeGeometry unit;
  GpuMesh mesh;
  std::vector<float> positions;
  std::vector<uint32_t> triangles;
  std::vector<float> colors;

  explicit ShapeBatch(ShapeGeometry g) : unit(std::move(g)) {}

  void build(std::span<const glm::mat4> models, std::span<const glm::vec3> instance_colors) {
    const size_t vertices = unit.vertices.size() / 3;
    positions.clear();
    triangles.clear();
    colors.clear();
    for (size_t i = 0; i < models.size(); ++i) {
      const uint32_t base = static_cast<uint32_t>(i * vertices);
      for (size_t v = 0; v < vertices; ++v) {
        const glm::vec4 p = models[i] * glm::vec4(unit.vertices[3 * v], unit.vertices[3 * v + 1],
                                                  unit.vertices[3 * v + 2], 1.0f);
        positions.insert(positions.end(), {p.x, p.y, p.z});
        colors.insert(colors.end(),
                      {instance_colors[i].r, instance_colors[i].g, instance_colors[i].b});
      }
      for (uint32_t index : unit.indices) triangles.push_back(base + index);
    }
    mesh.set_geometry(positions, triangles);
    mesh.set_colors(colors);
  }
};

Renderer::Renderer()
    : spheres_{std::make_unique<ShapeBatch>(unit_sphere(5, 8)),
               std::make_unique<ShapeBatch>(unit_sphere(8, 14)),
               std::make_unique<ShapeBatch>(unit_sphere(14, 24))},
      cylinders_(std::make_unique<ShapeBatch>(unit_cylinder(10))) {
  for (const ShaderProgram* p : {&mesh_program_, &points_program_}) {
    p->use();
    p->set("u_colormap", kColormapUnit);
    p->set("u_bones", kBonesUnit);
  }
  glUseProgram(0);
  for (Colormap map : all_colormaps()) {
    std::vector<uint8_t> texels;
    for (int i = 0; i < 256; ++i) {
      const glm::vec3 c = sample_colormap(map, i / 255.0f);
      for (int k = 0; k < 3; ++k)
        texels.push_back(static_cast<uint8_t>(std::lround(c[k] * 255.0f)));
    }
    GlObject texture(GlObjectKind::Texture);
    glBindTexture(GL_TEXTURE_2D, texture.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, 256, 1, 0, GL_RGB, GL_UNSIGNED_BYTE, texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    colormap_textures_.push_back(std::move(texture));
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  glBindVertexArray(lines_vao_.id());
  glBindBuffer(GL_ARRAY_BUFFER, lines_buffer_.id());
  const GLsizei stride = sizeof(LineVertex);
  glVertexAttribPointer(kPositionAttribute, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(kPositionAttribute);
  glVertexAttribPointer(kColorAttribute, 4, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(LineVertex, color)));
  glEnableVertexAttribArray(kColorAttribute);
  glBindVertexArray(screen_vao_.id());
  glBindBuffer(GL_ARRAY_BUFFER, screen_buffer_.id());
  constexpr GLsizei kScreenStride = 6 * sizeof(float);
  glVertexAttribPointer(kPositionAttribute, 2, GL_FLOAT, GL_FALSE, kScreenStride, nullptr);
  glEnableVertexAttribArray(kPositionAttribute);
  glVertexAttribPointer(kColorAttribute, 4, GL_FLOAT, GL_FALSE, kScreenStride,
                        reinterpret_cast<void*>(2 * sizeof(float)));
  glEnableVertexAttribArray(kColorAttribute);
  glBindVertexArray(0);
  check_gl("creating the renderer");
}

Renderer::~Renderer() = default;

void Renderer::begin_frame(const ViewParams& view, const Background& background) {
  view_ = view;
  glViewport(0, 0, view.viewport.x, view.viewport.y);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  glDepthMask(GL_TRUE);
  glClearColor(background.bottom.r, background.bottom.g, background.bottom.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_DEPTH_TEST);
  // A plain colour is only the clear (a full-screen pass costs a software rasteriser
  // about as much as a mesh).
  if (background.top != background.bottom) {
    background_program_.use();
    background_program_.set("u_top", background.top);
    background_program_.set("u_bottom", background.bottom);
    glBindVertexArray(empty_vao_.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthRange(kOverlayDepth, 1.0);
}

void Renderer::begin_overlay() { glDepthRange(0.0, kOverlayDepth); }

void Renderer::set_light_uniforms(const ShaderProgram& program) const {
  // Camera-fixed lights: towards the eye, and a key light up and to the right of it.
  const glm::mat3 camera_to_world = glm::transpose(glm::mat3(view_.view));
  const glm::vec3 to_eye = glm::normalize(camera_to_world * glm::vec3(0, 0, 1));
  const glm::vec3 key = glm::normalize(camera_to_world * glm::vec3(0.45f, 0.75f, 0.5f));
  program.set("u_view_direction", to_eye);
  program.set("u_key_direction", key);
  program.set("u_half_direction", glm::normalize(to_eye + key));
}

void Renderer::set_color_uniforms(const ShaderProgram& program, ColorSource source,
                                  const glm::vec3& color, const ScalarStyle& scalar) {
  program.set("u_color_source", static_cast<int>(source));
  program.set("u_color", color);
  program.set("u_scalar_range", glm::vec2(scalar.min, scalar.max));
  glActiveTexture(GL_TEXTURE0 + kColormapUnit);
  glBindTexture(GL_TEXTURE_2D, colormap_textures_[static_cast<size_t>(scalar.colormap)].id());
  glActiveTexture(GL_TEXTURE0);
}

void Renderer::draw_mesh(const GpuMesh& mesh, const MeshStyle& style) {
  if (mesh.vertex_count() == 0 || mesh.triangle_count() == 0) return;
  const ShaderProgram& p = mesh_program_;
  p.use();
  p.set("u_model", style.model);
  p.set("u_view_projection", view_.view_projection());
  set_light_uniforms(p);
  const bool skinned = style.bones && mesh.has_skin() && mesh.max_joint() < style.bones->count();
  p.set("u_skinned", skinned ? 1 : 0);
  if (skinned) style.bones->bind(kBonesUnit);
  ColorSource source = style.color_source;
  if ((source == ColorSource::PerVertex && !mesh.has_colors()) ||
      (source == ColorSource::Scalar && !mesh.has_scalars()))
    source = ColorSource::Uniform;
  mesh.bind();
  const GLsizei count = 3 * mesh.triangle_count();
  // Faces that cannot be seen are not rasterised (halves the work of a closed surface).
  if (mesh.hidden_side() != HiddenSide::None && style.opacity >= 1.0f) {
    const bool mirrored = glm::determinant(glm::mat3(style.model)) < 0.0f;
    const bool back = (mesh.hidden_side() == HiddenSide::Back) != mirrored;
    glEnable(GL_CULL_FACE);
    glCullFace(back ? GL_BACK : GL_FRONT);
  }
  if (style.surface) {
    set_color_uniforms(p, source, style.color, style.scalar);
    p.set("u_lit", style.lit ? 1 : 0);
    p.set("u_opacity", style.opacity);
    if (style.opacity < 1.0f) {
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    }
    if (style.wireframe) {
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(1.0f, 1.0f);
    }
    glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_BLEND);
  }
  if (style.wireframe) {
    set_color_uniforms(p, ColorSource::Uniform, glm::vec3(style.wire_color), style.scalar);
    p.set("u_lit", 0);
    p.set("u_opacity", style.wire_color.a);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
  glDisable(GL_CULL_FACE);
  glBindVertexArray(0);
}

void Renderer::draw_points(const GpuMesh& points, const PointStyle& style) {
  if (points.vertex_count() == 0) return;
  const ShaderProgram& p = points_program_;
  p.use();
  p.set("u_model", style.model);
  p.set("u_view_projection", view_.view_projection());
  p.set("u_radius", style.radius);
  p.set("u_pixels_per_unit", 0.5f * static_cast<float>(view_.viewport.y) * view_.projection[1][1]);
  ColorSource source = style.color_source;
  if ((source == ColorSource::PerVertex && !points.has_colors()) ||
      (source == ColorSource::Scalar && !points.has_scalars()))
    source = ColorSource::Uniform;
  set_color_uniforms(p, source, style.color, style.scalar);
  glEnable(GL_PROGRAM_POINT_SIZE);
  points.bind();
  glDrawArrays(GL_POINTS, 0, points.vertex_count());
  glBindVertexArray(0);
  glDisable(GL_PROGRAM_POINT_SIZE);
}

void Renderer::draw_batch(ShapeBatch& batch, std::span<const glm::mat4> models,
                          std::span<const glm::vec3> colors) {
  if (models.empty()) return;
  batch.build(models, colors);
  MeshStyle style;
  style.color_source = ColorSource::PerVertex;
  draw_mesh(batch.mesh, style);
}

void Renderer::draw_spheres(std::span<const SphereInstance> spheres) {
  std::vector<glm::mat4> models;
  std::vector<glm::vec3> colors;
  // Tessellate for the largest sphere on screen: small joints need few triangles, and a
  // software rasteriser pays for every one.
  float largest_pixels = 0.0f;
  const float pixels_per_unit =
      0.5f * static_cast<float>(view_.viewport.y) * view_.projection[1][1];
  for (const auto& s : spheres) {
    models.push_back(glm::scale(glm::translate(glm::mat4(1.0f), s.center), glm::vec3(s.radius)));
    colors.push_back(s.color);
    const float depth = std::max(glm::length(s.center - view_.eye), 1e-6f);
    largest_pixels = std::max(largest_pixels, s.radius * pixels_per_unit / depth);
  }
  const size_t level = largest_pixels < 12.0f ? 0 : largest_pixels < 40.0f ? 1 : 2;
  draw_batch(*spheres_[level], models, colors);
}

void Renderer::draw_cylinders(std::span<const CylinderInstance> cylinders) {
  std::vector<glm::mat4> models;
  std::vector<glm::vec3> colors;
  for (const auto& c : cylinders) {
    const glm::vec3 axis = c.to - c.from;
    const float length = glm::length(axis);
    if (!(length > 0.0f)) continue;
    const glm::vec3 z = axis / length;
    const glm::vec3 helper = std::abs(z.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 x = glm::normalize(glm::cross(helper, z));
    const glm::vec3 y = glm::cross(z, x);
    models.emplace_back(glm::vec4(x * c.radius, 0.0f), glm::vec4(y * c.radius, 0.0f),
                        glm::vec4(axis, 0.0f), glm::vec4(c.from, 1.0f));
    colors.push_back(c.color);
  }
  draw_batch(*cylinders_, models, colors);
}

void Renderer::draw_lines(std::span<const LineVertex> segments) {
  if (segments.size() < 2) return;
  lines_program_.use();
  lines_program_.set("u_view_projection", view_.view_projection());
  glBindVertexArray(lines_vao_.id());
  upload_buffer(lines_buffer_, GL_ARRAY_BUFFER, segments.size_bytes(), segments.data(),
                GL_STREAM_DRAW);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(segments.size() / 2 * 2));
  glDisable(GL_BLEND);
  glBindVertexArray(0);
}

void Renderer::draw_screen_rects(std::span<const ScreenRect> rects) {
  if (rects.empty()) return;
  std::vector<float> data;
  data.reserve(rects.size() * 36);
  bool translucent = false;
  for (const ScreenRect& r : rects) {
    const glm::vec2 corners[6] = {r.min, {r.max.x, r.min.y}, r.max, r.min,
                                  r.max, {r.min.x, r.max.y}};
    for (const glm::vec2& c : corners)
      data.insert(data.end(), {c.x, c.y, r.color.r, r.color.g, r.color.b, r.color.a});
    translucent |= r.color.a < 1.0f;
  }
  screen_program_.use();
  screen_program_.set("u_viewport", glm::vec2(view_.viewport));
  glBindVertexArray(screen_vao_.id());
  upload_buffer(screen_buffer_, GL_ARRAY_BUFFER, data.size() * sizeof(float), data.data(),
                GL_STREAM_DRAW);
  glDisable(GL_DEPTH_TEST);
  if (translucent) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  }
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(6 * rects.size()));
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glBindVertexArray(0);
}

std::vector<float> Renderer::skinned_positions(const GpuMesh& mesh, const BoneTexture& bones) {
  if (!feedback_program_) {
    feedback_program_ = std::make_unique<ShaderProgram>(
        "mesh.vert", "mesh.frag", std::vector<const char*>{"v_world_position"});
    feedback_program_->use();
    feedback_program_->set("u_colormap", kColormapUnit);
    feedback_program_->set("u_bones", kBonesUnit);
  }
  const int n = mesh.vertex_count();
  std::vector<float> out(3 * static_cast<size_t>(n));
  if (n == 0) return out;
  const ShaderProgram& p = *feedback_program_;
  p.use();
  p.set("u_model", glm::mat4(1.0f));
  p.set("u_view_projection", glm::mat4(1.0f));
  const bool skinned = mesh.has_skin() && mesh.max_joint() < bones.count();
  p.set("u_skinned", skinned ? 1 : 0);
  bones.bind(kBonesUnit);
  // Drawing needs a complete framebuffer even with rasterisation off (a surfaceless
  // context has none of its own).
  GLint previous_framebuffer = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous_framebuffer);
  if (!feedback_target_) feedback_target_ = std::make_unique<RenderTarget>(1, 1);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, feedback_target_->framebuffer());
  GlObject captured(GlObjectKind::Buffer);
  upload_buffer(captured, GL_TRANSFORM_FEEDBACK_BUFFER, out.size() * sizeof(float), nullptr,
                GL_STREAM_READ);
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, captured.id());
  glEnable(GL_RASTERIZER_DISCARD);
  mesh.bind();
  glBeginTransformFeedback(GL_POINTS);
  glDrawArrays(GL_POINTS, 0, n);
  glEndTransformFeedback();
  glBindVertexArray(0);
  glDisable(GL_RASTERIZER_DISCARD);
  glGetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0,
                     static_cast<GLsizeiptr>(out.size() * sizeof(float)), out.data());
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(previous_framebuffer));
  check_gl("capturing skinned positions");
  return out;
}

void append_skeleton(std::span<const glm::vec3> joints, std::span<const int> parents,
                     const SkeletonStyle& style, std::vector<SphereInstance>& spheres,
                     std::vector<CylinderInstance>& cylinders) {
  for (size_t j = 0; j < joints.size(); ++j) {
    const bool selected = static_cast<int>(j) == style.selected;
    spheres.push_back({joints[j], style.joint_radius * (selected ? 1.5f : 1.0f),
                       selected ? style.selected_color : style.joint_color});
    const int parent = j < parents.size() ? parents[j] : -1;
    if (parent >= 0 && parent < static_cast<int>(joints.size()))
      cylinders.push_back({joints[parent], joints[j], style.bone_radius, style.bone_color});
  }
}

}  // namespace bsc::engine
