#pragma once
// Reading meshes into raw arrays, before validation: OBJ and OFF by the project's own
// readers (obj_reader.h, off_reader.h), PLY and STL through OpenMesh behind cheap header
// checks (mesh_headers.h), XYZ point sets. See validation.h for what is checked on load.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "mesh.h"
#include "mesh_headers.h"

namespace bsc {

// What a file holds, as written: indices are not checked yet.
struct RawMesh {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> triangles;  // polygons fan-triangulated
  int polygons_triangulated = 0;              // input faces with more than 3 corners
  int short_faces = 0;                        // input faces with fewer than 3 corners
};

// File extensions the readers understand, lower case without the dot.
bool is_supported_mesh_extension(const std::string& extension);
const std::vector<std::string>& supported_mesh_extensions();

// Reads a file. Throws InputError naming the file when it is missing, not a regular file,
// unreadable, of an unknown format, has a header inconsistent with its size (checked
// before parsing: mesh_headers.h), cannot be parsed, or holds more than `max_vertices`
// vertices (clamped to kMaxFileVertices) or kFacesPerVertexLimit times as many faces;
// nothing beyond the limit is allocated. Safe to call from several threads at once (each
// thread parses with its own reader instances).
RawMesh read_raw_mesh(const std::filesystem::path& path, long long max_vertices = kMaxFileVertices);

// Writes a triangle mesh (or a point set) as OBJ, to a temporary file renamed into place.
void write_obj(const std::filesystem::path& path, const Mesh& mesh);

}  // namespace bsc
