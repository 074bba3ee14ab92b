#pragma once
// ASCII OFF (OFF, COFF, NOFF, STOFF and their combinations) read by the project itself:
// OpenMesh's ASCII OFF reader does not stop at a token it cannot parse (the values after it
// are left uninitialised, and a bad face count can make it loop for billions of steps).
#include <filesystem>

#include "mesh_io.h"

namespace bsc {

// Reads the vertex positions and faces (one vertex or face per line, as every OFF writer
// does; further values on a line, such as colours or normals, are ignored). Throws
// InputError naming the file and the line for a token that is not a number, a non-finite
// coordinate, a truncated file or more than `max_vertices` vertices.
RawMesh read_off_ascii(const std::filesystem::path& path, long long max_vertices);

}  // namespace bsc
