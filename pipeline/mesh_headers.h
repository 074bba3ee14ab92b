#pragma once
// Cheap sanity checks of a mesh file's header against its size, run before a file is handed
// to OpenMesh: its readers trust the counts of a header, so a garbage or truncated file can
// cost seconds of CPU or gigabytes of memory there. Each check reads only the first bytes.
#include <cstdint>
#include <string>
#include <string_view>

namespace bsc {

// The hard limit of the loaders: a file declaring (or holding) more vertices is refused
// before its vertices are allocated. Faces may number up to kFacesPerVertexLimit times the
// vertex limit (a closed surface has about two faces per vertex).
constexpr long long kMaxFileVertices = 4'000'000;
constexpr long long kFacesPerVertexLimit = 4;

// How many leading bytes of a file the checks need (a longer PLY header is refused).
constexpr std::size_t kMeshHeaderBytes = 64 * 1024;

// Checks `head` (the first bytes of the file, up to kMeshHeaderBytes) of a file of
// `file_size` bytes in the format `extension` ("off", "ply", "stl"; others pass). Throws
// InputError(file, "not a valid .EXT file: ...") when the header is malformed, declares more
// elements than the file can hold, or more than `max_vertices` vertices.
void check_mesh_header(const std::string& file, const std::string& extension, std::string_view head,
                       std::uint64_t file_size, long long max_vertices = kMaxFileVertices);

}  // namespace bsc
