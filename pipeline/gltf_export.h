#pragma once
// Rigged, animated glTF 2.0 export of a Rig, for Blender, game engines and the web.
//
// Content: one mesh node (skinned, no transform) holding the bind mesh with POSITION,
// NORMAL, JOINTS_0 and WEIGHTS_0, exactly one glTF vertex per source vertex in the source
// order; a skin whose joints are the skeleton's joints (skin joint j = skeleton joint j,
// node names = joint names) followed by one zero-weight "<leaf>_end" joint per leaf
// (gltf_bones.h); one animation "sequence" with a LINEAR translation and rotation channel
// per skeleton joint and one key per rig frame at t_k = k / fps; asset.generator
// "BSC Rig <version>" and asset.extras {"source", "frames", "fps"}. y-up metres, as glTF.
// GLB by default; glTF JSON + a .bin beside it on request. Files are replaced atomically.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>

#include "rig.h"

namespace bsc {

enum class GltfFormat {
  kAuto,  // by the output's extension: ".gltf" -> kGltf, anything else -> kGlb
  kGlb,   // one binary file
  kGltf,  // JSON (.gltf) + "<stem>.bin" in the same directory
};

struct GltfExportOptions {
  GltfFormat format = GltfFormat::kAuto;
};

// Writes the rig. Throws InputError for an invalid rig (validate_rig), for a format that
// contradicts the extension (a .glb path with kGltf and vice versa), or when the file
// cannot be written; an existing file at `out` is then left as it was. For kGltf the .bin
// is written (atomically) before the .gltf that refers to it.
void export_rig_gltf(const Rig& rig, const std::filesystem::path& out,
                     const GltfExportOptions& options = {});

// The format export_rig_gltf writes for `out` and `requested`.
GltfFormat resolve_gltf_format(const std::filesystem::path& out, GltfFormat requested);

// Skin weights as stored in WEIGHTS_0 / JOINTS_0: float weights in decreasing order whose
// float32 running sum is 1 within the Khronos validator's tolerance (2e-7 per non-zero
// weight), each joint at most once among the non-zero weights, zero weights with joint 0.
struct GltfSkinAttributes {
  Eigen::Matrix<std::uint16_t, Eigen::Dynamic, 4, Eigen::RowMajor> joints;
  Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor> weights;
};
GltfSkinAttributes gltf_skin_attributes(const SkinWeights& weights);

}  // namespace bsc
