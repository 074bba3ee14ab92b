#include "gpu_mesh.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace bsc::engine {

GpuMesh::GpuMesh() {
  bind();
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_.id());
  glBindVertexArray(0);
}

void GpuMesh::require(size_t size, size_t per_vertex, const char* what) const {
  if (size != per_vertex * static_cast<size_t>(vertex_count_))
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(per_vertex) +
                                " values per vertex for " + std::to_string(vertex_count_) +
                                " vertices, got " + std::to_string(size));
}

void GpuMesh::enable(GLuint location, const GlObject& buffer, int components, bool integer) {
  bind();
  glBindBuffer(GL_ARRAY_BUFFER, buffer.id());
  if (integer)
    glVertexAttribIPointer(location, components, GL_INT, 0, nullptr);
  else
    glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(location);
  glBindVertexArray(0);
}

void GpuMesh::set_geometry(std::span<const float> positions, std::span<const uint32_t> triangles) {
  if (positions.size() % 3 != 0) throw std::invalid_argument("positions: not 3 floats per vertex");
  if (triangles.size() % 3 != 0) throw std::invalid_argument("triangles: not 3 indices per face");
  const size_t n = positions.size() / 3;
  for (uint32_t v : triangles)
    if (v >= n)
      throw std::invalid_argument("triangles: vertex index " + std::to_string(v) + " out of range");
  const bool same_vertices = static_cast<int>(n) == vertex_count_;
  // A sequence often keeps its connectivity from frame to frame: then so does the answer.
  const bool same_triangles = same_vertices && triangles.size() == triangles_.size() &&
                              std::equal(triangles.begin(), triangles.end(), triangles_.begin());
  vertex_count_ = static_cast<int>(n);
  triangle_count_ = static_cast<int>(triangles.size() / 3);
  triangles_.assign(triangles.begin(), triangles.end());
  bind();
  upload_buffer(indices_, GL_ELEMENT_ARRAY_BUFFER, triangles.size() * sizeof(uint32_t),
                triangles.data());
  glBindVertexArray(0);
  if (!same_vertices) {
    set_colors({});
    set_scalars({});
    set_skin({}, {});
  }
  set_positions(positions);
  if (!same_triangles) hidden_side_ = engine::hidden_side(positions, triangles);
}

void GpuMesh::set_positions(std::span<const float> positions) {
  require(positions.size(), 3, "positions");
  upload_buffer(positions_, GL_ARRAY_BUFFER, positions.size_bytes(), positions.data(),
                GL_DYNAMIC_DRAW);
  enable(kPositionAttribute, positions_, 3, false);
  const std::vector<float> normals = vertex_normals(positions, triangles_);
  upload_buffer(normals_, GL_ARRAY_BUFFER, normals.size() * sizeof(float), normals.data(),
                GL_DYNAMIC_DRAW);
  enable(kNormalAttribute, normals_, 3, false);
  bounds_ = bounds_of(positions);
}

void GpuMesh::set_colors(std::span<const float> rgb) {
  has_colors_ = !rgb.empty();
  if (!has_colors_) {
    bind();
    glDisableVertexAttribArray(kColorAttribute);
    glBindVertexArray(0);
    return;
  }
  require(rgb.size(), 3, "colors");
  upload_buffer(colors_, GL_ARRAY_BUFFER, rgb.size_bytes(), rgb.data(), GL_DYNAMIC_DRAW);
  enable(kColorAttribute, colors_, 3, false);
}

void GpuMesh::set_scalars(std::span<const float> values) {
  has_scalars_ = !values.empty();
  if (!has_scalars_) {
    bind();
    glDisableVertexAttribArray(kScalarAttribute);
    glBindVertexArray(0);
    return;
  }
  require(values.size(), 1, "scalars");
  upload_buffer(scalars_, GL_ARRAY_BUFFER, values.size_bytes(), values.data(), GL_DYNAMIC_DRAW);
  enable(kScalarAttribute, scalars_, 1, false);
}

void GpuMesh::set_skin(std::span<const int32_t> joints, std::span<const float> weights) {
  has_skin_ = !joints.empty();
  max_joint_ = -1;
  if (!has_skin_) {
    bind();
    glDisableVertexAttribArray(kJointsAttribute);
    glDisableVertexAttribArray(kWeightsAttribute);
    glBindVertexArray(0);
    return;
  }
  require(joints.size(), 4, "skin joints");
  require(weights.size(), 4, "skin weights");
  for (int32_t j : joints)
    if (j < 0) throw std::invalid_argument("skin joints: negative joint index");
  max_joint_ = *std::max_element(joints.begin(), joints.end());
  upload_buffer(joints_, GL_ARRAY_BUFFER, joints.size_bytes(), joints.data());
  enable(kJointsAttribute, joints_, 4, true);
  upload_buffer(weights_, GL_ARRAY_BUFFER, weights.size_bytes(), weights.data());
  enable(kWeightsAttribute, weights_, 4, false);
}

}  // namespace bsc::engine
