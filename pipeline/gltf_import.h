#pragma once
// Reads a rig back from a .glb / .gltf that export_rig_gltf wrote (`bsc export`, round-trip
// tests): the bind mesh, the skeleton (skin joints without the "<leaf>_end" markers), the
// skin weights, one frame per key of the first animation with the global transforms in
// rig.h's convention, and the source and frame file names and fps from asset.extras.
// Also reads other skinned glTF files as far as they fit a Rig (one skinned primitive, a
// single skeleton root, rigid joint transforms; scale is ignored).
#include <filesystem>

#include "rig.h"

namespace bsc {

// Throws InputError naming the file when it cannot be read or does not hold a skinned mesh
// whose skeleton and weights make a valid rig (validate_rig).
Rig import_rig_gltf(const std::filesystem::path& file);

}  // namespace bsc
