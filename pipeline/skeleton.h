#pragma once
// A joint skeleton: named joints in a tree (parent index, -1 for the root), with positions.
// File format (as ../shared/data/cesiumman/source_skeleton.json):
//   {"joints": [{"name": "pelvis", "parent": -1, "position": [x, y, z]}, ...]}
// optionally with "vertex_joint": [j0, j1, ...] (each source vertex's joint).
#include <filesystem>
#include <string>
#include <vector>

#include "mesh.h"

namespace bsc {

struct Joint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  // A helper bone (helper_bones.h): it drives skin but is not part of the skeleton
  // (not in skeletons.json, not drawn, no bone length of its own).
  bool helper = false;
};

struct Skeleton {
  std::vector<Joint> joints;
  int size() const { return static_cast<int>(joints.size()); }
  std::vector<int> parents() const;
  // Joint positions as rows.
  Vertices positions() const;
  void set_positions(const Vertices& P);
  // Joints that are not helper bones. Helpers come after them (helper_bones.h), so these
  // are joints 0 .. skeleton_size() - 1.
  int skeleton_size() const;
  // The skeleton without its helper bones.
  Skeleton without_helpers() const;
  // Children lists and a root-first order (every parent before its children).
  std::vector<std::vector<int>> children() const;
  std::vector<int> topological_order() const;
};

// The same for a bare parent array (-1 at a root): children lists (parents out of range
// ignored) and a root-first order (joints on a cycle are left out of it).
std::vector<std::vector<int>> children_of(const std::vector<int>& parents);
std::vector<int> root_first_order(const std::vector<int>& parents);

// Checks the hierarchy: exactly one root, parents in range, no cycle, unique names.
// Returns an empty string when valid, else the problem.
std::string validate_hierarchy(const std::vector<int>& parents);

// Reads a skeleton file; throws InputError naming the file on malformed JSON, missing
// fields, a bad parent or a cycle. `vertex_joint` (may be null) receives the optional
// per-vertex joint array.
Skeleton read_skeleton(const std::filesystem::path& path, std::vector<int>* vertex_joint = nullptr);

// Serialises a skeleton (and, when given, each vertex's joint) as the file format.
std::string skeleton_to_json(const Skeleton& skeleton,
                             const std::vector<int>* vertex_joint = nullptr);
void write_skeleton(const std::filesystem::path& path, const Skeleton& skeleton,
                    const std::vector<int>* vertex_joint = nullptr);

}  // namespace bsc
