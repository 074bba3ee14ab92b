#pragma once
// Wavefront OBJ read by the project itself: OpenMesh's OBJ reader aborts the process (a
// failed assertion) on some malformed face records, which no caller can catch.
#include <filesystem>

#include "mesh_io.h"

namespace bsc {

// Reads "v x y z [w]" and "f a b c ..." records (corners "v", "v/t", "v//n", "v/t/n";
// negative indices count back from the last vertex; "\" continues a line); every other
// record is ignored. Indices are stored as written (validation reports those out of range).
// Throws InputError naming the file and the line for a coordinate that is not a finite
// number, a malformed corner, or more vertices or faces than the limit.
RawMesh read_obj(const std::filesystem::path& path, long long max_vertices);

}  // namespace bsc
