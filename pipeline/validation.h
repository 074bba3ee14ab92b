#pragma once
// Validation on load: what is wrong with a mesh file, and the cleaned mesh the
// pipeline works on. Errors make a file unusable; warnings are repaired or reported.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mesh.h"
#include "mesh_io.h"

namespace bsc {

enum class Severity { Info, Warning, Error };
const char* to_string(Severity severity);

struct Finding {
  std::string code;  // stable identifier, e.g. "non_manifold_edge"
  Severity severity = Severity::Info;
  int count = 0;     // how many elements are affected
  std::string message;
};

struct MeshStats {
  int vertices = 0;
  int faces = 0;
  BoundingBox box;
  double area = 0;
  int components = 0;
  std::optional<int> genus;  // of all components together; unset when not a manifold
  int boundary_loops = 0;
  bool closed = false;
  bool manifold = false;
};

struct MeshReport {
  std::string file;
  MeshStats stats;  // of the file as read (all components)
  std::vector<Finding> findings;
  bool has_errors() const;
  // The first error, as "file: problem", for a one-line message.
  std::string first_error() const;
};

struct LoadOptions {
  // Drop degenerate and duplicate faces with a warning instead of refusing the file.
  bool repair = true;
  // Accept a file with vertices and no faces (a point-set target).
  bool allow_point_set = false;
  // Keep only the largest connected component (always reported).
  bool keep_largest_component = true;
  // Refuse files with more vertices than this (read_raw_mesh; at most kMaxFileVertices).
  long long max_vertices = kMaxFileVertices;
};

struct LoadedMesh {
  Mesh mesh;
  // Mesh vertex -> vertex index in the file (several mesh vertices share one where a
  // bow-tie vertex was split).
  std::vector<int> file_index;
  int file_vertices = 0;  // vertices in the file
  // Mesh vertex v's index in the file; -1 past the loaded mesh's vertices (those of caps
  // added after them, hole_filling.h).
  int file_vertex(int v) const {
    return v >= 0 && v < static_cast<int>(file_index.size()) ? file_index[v] : -1;
  }
  MeshReport report;
};

// Checks a raw mesh. Never throws for content problems: every problem is a finding.
MeshReport inspect_mesh(const RawMesh& raw, const std::string& file);

// Cleans a raw mesh per options. Throws InputError naming the file and its first
// problem when the mesh cannot be used.
LoadedMesh clean_mesh(const RawMesh& raw, const std::string& file, const LoadOptions& options);

// read_raw_mesh + clean_mesh.
LoadedMesh load_mesh(const std::filesystem::path& path, const LoadOptions& options = {});

}  // namespace bsc
