#pragma once
// A triangle mesh or point set on the GPU. Positions are required; colours, scalars and
// skin influences are optional and a draw uses what is present.
#include <cstdint>
#include <span>

#include "geometry.h"
#include "gl_objects.h"

namespace bsc::engine {

// Vertex attribute locations shared with shaders/mesh.vert and points.vert.
enum AttributeLocation : GLuint {
  kPositionAttribute = 0,
  kNormalAttribute = 1,
  kColorAttribute = 2,
  kScalarAttribute = 3,
  kJointsAttribute = 4,
  kWeightsAttribute = 5,
};

class GpuMesh {
 public:
  GpuMesh();

  // Positions (3 floats per vertex) and triangles (3 indices per face; empty for a point
  // set). Vertex normals are computed here. Removes colours, scalars and skin when the
  // vertex count changes. Throws std::invalid_argument on bad sizes or indices.
  void set_geometry(std::span<const float> positions, std::span<const uint32_t> triangles);
  // New positions for the same vertices and triangles (e.g. the next pose).
  void set_positions(std::span<const float> positions);
  void set_colors(std::span<const float> rgb);      // 3 per vertex in [0, 1]; empty removes
  void set_scalars(std::span<const float> values);  // 1 per vertex; empty removes
  // Four (joint, weight) influences per vertex for GPU skinning; empty removes.
  void set_skin(std::span<const int32_t> joints, std::span<const float> weights);

  int vertex_count() const { return vertex_count_; }
  int triangle_count() const { return triangle_count_; }
  bool has_colors() const { return has_colors_; }
  bool has_scalars() const { return has_scalars_; }
  bool has_skin() const { return has_skin_; }
  // Largest joint index the skin refers to (-1 without skin).
  int max_joint() const { return max_joint_; }
  const Bounds& bounds() const { return bounds_; }
  // Faces a draw may cull (see hidden_side), from the last set_geometry.
  HiddenSide hidden_side() const { return hidden_side_; }

  void bind() const { glBindVertexArray(vao_.id()); }

 private:
  void enable(GLuint location, const GlObject& buffer, int components, bool integer);
  void require(size_t size, size_t per_vertex, const char* what) const;

  GlObject vao_{GlObjectKind::VertexArray};
  GlObject positions_{GlObjectKind::Buffer}, normals_{GlObjectKind::Buffer};
  GlObject colors_{GlObjectKind::Buffer}, scalars_{GlObjectKind::Buffer};
  GlObject joints_{GlObjectKind::Buffer}, weights_{GlObjectKind::Buffer};
  GlObject indices_{GlObjectKind::Buffer};
  std::vector<uint32_t> triangles_;  // kept to recompute normals in set_positions
  int vertex_count_ = 0, triangle_count_ = 0, max_joint_ = -1;
  bool has_colors_ = false, has_scalars_ = false, has_skin_ = false;
  Bounds bounds_;
  HiddenSide hidden_side_ = HiddenSide::None;
};

}  // namespace bsc::engine
