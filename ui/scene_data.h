#pragma once
// Pipeline results turned into the engine's plain arrays (no OpenGL here): flat positions
// and indices, skin influences, skinning matrices, joint positions, colours.
#include <cstdint>
#include <glm/glm.hpp>
#include <utility>
#include <vector>

#include "rig.h"
#include "skeleton.h"

namespace bsc::viewer {

std::vector<float> flat_positions(const Vertices& V);
std::vector<uint32_t> flat_triangles(const Faces& F);
std::vector<glm::vec3> points_of(const Vertices& P);  // one per row

// Four (joint, weight) pairs per vertex, as GpuMesh::set_skin takes them.
void skin_arrays(const SkinWeights& weights, std::vector<int32_t>& joints,
                 std::vector<float>& values);

// Per joint j: G_j * translate(-p_j), taking bind-pose positions to posed ones (rig.h).
std::vector<glm::mat4> skinning_matrices(const Skeleton& skeleton,
                                         const std::vector<RigidTransform>& global);
// Posed joint positions q_j (the translations of the global transforms).
std::vector<glm::vec3> posed_joints(const std::vector<RigidTransform>& global);
// Linear blend skinning of one vertex on the CPU (for a few points such as base points).
Eigen::Vector3d skin_vertex(const Eigen::Vector3d& v, int vertex, const SkinWeights& weights,
                            const Skeleton& skeleton, const std::vector<RigidTransform>& global);

// Whether skin weights and transforms fit the skeleton and a mesh of n vertices, so the
// skinned preview can be drawn.
bool can_skin(const Skeleton& skeleton, const SkinWeights& weights, int vertices,
              const std::vector<RigidTransform>& global);

// RGB per vertex from its position in the bounding box (the colour of "where on the
// source"), 3 floats per vertex.
std::vector<float> position_colors(const Vertices& V);
// Colour transfer through a correspondence (source vertex -> target vertex): each target
// vertex gets the mean colour of the source vertices mapped to it, `unmapped` if none.
// Entries of the map out of range are ignored.
std::vector<float> transfer_colors(const std::vector<float>& source_colors,
                                   const std::vector<int>& map, int target_vertices,
                                   const glm::vec3& unmapped);

// Finite minimum and maximum of a field ({0, 1} when it has no finite value; widened when
// constant).
std::pair<float, float> field_range(const Eigen::VectorXf& values);

}  // namespace bsc::viewer
