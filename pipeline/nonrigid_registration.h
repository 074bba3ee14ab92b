#pragma once
// Non-rigid registration of the source surface onto a target, from an initial dense map
// (beyond the paper). Distances to a handful of base points leave the position around a
// limb's circumference ambiguous; deforming the source onto the target and reading the
// map off the aligned surfaces resolves it with the shape itself.
//
// Deformation graph (Sumner et al. 2007 style): nodes are farthest-point samples of the
// source, each with a rigid transform; a vertex moves with the blend of its nearby
// nodes. Each iteration pairs every deformed vertex with its closest compatible target
// point (plus, early on, its image under the initial map), fits every node's rotation
// and translation to its vertices' pairs by Procrustes, tied to its neighbours' motion.
#include <vector>

#include "kdtree.h"
#include "mesh.h"
#include "parallel.h"
#include "topology.h"

namespace bsc {

class FastMarching;

struct RegistrationOptions {
  int nodes = 160;  // graph nodes (farthest-point samples of the source)
  int iterations = 20;
  // Closest-point pairs farther apart than this (x sqrt(area)) or with normals less
  // aligned than `min_normal_dot` are ignored.
  double max_pair_distance = 0.08;
  double min_normal_dot = 0.5;
  // Weight of the initial map's pairs relative to closest-point pairs: starts at
  // `prior_weight` and halves every `prior_half_life` iterations.
  double prior_weight = 1.0;
  double prior_half_life = 3.0;
  // Weight of each neighbouring node's motion in a node's fit, relative to the node's
  // total vertex weight.
  double smoothness = 0.3;
  // Only every stride-th vertex takes part in the pairs and fits (all are moved at the
  // end): a coarse, cheap registration for testing hypotheses.
  int stride = 1;
  // From the second step on, find a vertex's closest compatible target point by walking
  // the target's edges from the last one instead of querying the tree (targets with
  // adjacency only). Measured on the crane's 174 pairs: the same mean error, 10 % less
  // time per frame. With stride 1 the reverse pairs likewise walk the moved source's edges
  // from each target point's last nearest vertex, instead of a tree of the moved source
  // per step: the crane's rig round 20 % faster (43-46 -> 35-38 s, interleaved), skinning
  // RMSE 1.512 -> 1.510 %; CesiumMan 0.476 -> 0.477 % (given skeleton), 1.151 -> 1.156 %.
  bool walk_closest_points = true;
  // Weight of the reverse pairs: every target point pulls the nearest compatible source
  // vertex towards itself, so target regions the source left uncovered draw it back (the
  // source-to-target pairs are point-to-plane and let it slide). 0: off. Measured with 0.5
  // against 0 (`bsc rig`, skinning RMSE): crane 175 frames 1.512 / 1.578 %; CesiumMan
  // extracted 1.151 / 1.182 %, every third frame 1.211 / 1.249 %, with its given skeleton
  // 0.476 / 0.485 % (joint error 0.334 / 0.336 %); crane wall +5-10 % (interleaved).
  double reverse_weight = 0.5;
};

struct DeformationGraph {
  std::vector<int> nodes;                   // source vertices
  std::vector<std::vector<int>> neighbors;  // node adjacency (touching geodesic Voronoi cells)
  Eigen::Matrix<int, Eigen::Dynamic, 4> vertex_nodes;  // per vertex: up to 4 nodes (-1 unused)
  Eigen::Matrix<double, Eigen::Dynamic, 4> vertex_weights;
};

DeformationGraph deformation_graph(const Mesh& mesh, const FastMarching& geodesics, int nodes);

struct RegistrationResult {
  Vertices deformed;             // source vertices moved onto the target
  std::vector<double> residual;  // mean closest-point distance per iteration (x sqrt(area))
  std::vector<double>
      paired;  // fraction of vertices with a compatible closest point, per iteration
  // How well the surfaces ended up aligned (lower is better): the last residual plus a
  // penalty for vertices left without a compatible target point.
  double alignment_cost() const;
};

// What the registration reads of a target: points, unit normals and a k-d tree over the
// points. Built once per target when several registrations run onto it (the hypothesis
// trials and the final one).
struct RegistrationTarget {
  explicit RegistrationTarget(const Mesh& mesh);
  RegistrationTarget(const Vertices& points,
                     const Eigen::Matrix<double, Eigen::Dynamic, 3>& normals);
  Vertices points;
  Eigen::Matrix<double, Eigen::Dynamic, 3> normals;
  KdTree tree;
  // The mesh's vertex adjacency (empty for bare points): once a vertex has a closest
  // point, the next iteration's is found by walking from it instead of a tree query.
  VertexAdjacency adjacency;
};

RegistrationResult register_nonrigid(const Mesh& source, const DeformationGraph& graph,
                                     const RegistrationTarget& target, const Vertices& prior_points,
                                     const Eigen::VectorXd& prior_weights, double sqrt_area,
                                     const RegistrationOptions& options = {},
                                     const CancelToken* cancel = nullptr);

// prior_points: where each source vertex should go according to an initial map, trusted
// with prior_weights (0: no prior for that vertex).
RegistrationResult register_nonrigid(const Mesh& source, const DeformationGraph& graph,
                                     const Mesh& target, const Vertices& prior_points,
                                     const Eigen::VectorXd& prior_weights, double sqrt_area,
                                     const RegistrationOptions& options = {},
                                     const CancelToken* cancel = nullptr);
// The same onto target points with unit normals (n x 3): all the registration reads of a
// target, so a point set (point_cloud.h normals) serves as well as a mesh.
RegistrationResult register_nonrigid(const Mesh& source, const DeformationGraph& graph,
                                     const Vertices& target_points,
                                     const Eigen::Matrix<double, Eigen::Dynamic, 3>& target_normals,
                                     const Vertices& prior_points,
                                     const Eigen::VectorXd& prior_weights, double sqrt_area,
                                     const RegistrationOptions& options = {},
                                     const CancelToken* cancel = nullptr);

}  // namespace bsc
