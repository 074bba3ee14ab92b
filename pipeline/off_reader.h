#pragma once
// OFF (OFF, COFF, NOFF, STOFF and their combinations; ASCII and binary) read by the project
// itself: OpenMesh's ASCII OFF reader does not stop at a token it cannot parse (the values
// after it are left uninitialised, and a bad face count can make it loop for billions of
// steps), and its binary reader hangs on junk counts.
#include <filesystem>

#include "mesh_io.h"

namespace bsc {

// Reads the vertex positions and faces (one vertex or face per line, as every OFF writer
// does; further values on a line, such as colours or normals, are ignored). Throws
// InputError naming the file and the line for a token that is not a number, a non-finite
// coordinate, a truncated file or more than `max_vertices` vertices.
RawMesh read_off_ascii(const std::filesystem::path& path, long long max_vertices);

// Binary OFF ("OFF BINARY"): int32 counts, float32 coordinates, faces with their colour
// values skipped; big-endian as the format says, or little-endian when only that reading
// fits the file. Throws InputError for a truncated or inconsistent file.
RawMesh read_off_binary(const std::filesystem::path& path, long long max_vertices);

}  // namespace bsc
