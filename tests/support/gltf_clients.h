#pragma once
// Real glTF clients as checks: the Khronos validator (node, tests/gltf/validate.js) and
// Blender's own importer (tests/gltf/blender_check.py), compared with the pipeline's LBS.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rig.h"

namespace bsc::test {

// Why a client cannot run here (nullopt: it can).
std::optional<std::string> gltf_validator_unavailable();
std::optional<std::string> blender_unavailable();

struct ValidatorReport {
  int errors = -1, warnings = -1, infos = -1, hints = -1;
  std::string summary;  // "E errors, W warnings, I infos, H hints"
  std::string issues;   // one line per issue: severity code pointer: message
};
// Throws std::runtime_error when the validator cannot read the file.
ValidatorReport run_gltf_validator(const std::filesystem::path& file);

struct BlenderBone {
  std::string name, parent;
  Eigen::Vector3d head, tail;  // Blender world space (z-up)
};
struct BlenderReport {
  int armatures = 0, meshes = 0, vertices = 0;
  std::vector<BlenderBone> bones;
  double scene_fps = 0;
  bool has_action = false;
  double frame_start = 0, frame_end = 0;
  int keys_min = 0, keys_max = 0, curves = 0;
  std::vector<double> times;
  std::vector<Vertices> positions;  // evaluated mesh, Blender world space, per time
  double seconds = 0;               // wall time of the Blender run
};
// Throws std::runtime_error when Blender fails.
BlenderReport run_blender_check(const std::filesystem::path& file,
                                const std::vector<double>& times);

// glTF (y-up) to Blender (z-up): (x, y, z) -> (x, -z, y).
Eigen::Vector3d gltf_to_blender(const Eigen::Vector3d& p);

// The frames a client check looks at: the first, the middle and the last.
std::vector<int> check_frames(const Rig& rig);

// Per checked frame, max |Blender vertex - skin_vertices(rig)| / bind bounding-box diagonal;
// throws std::runtime_error when the vertex counts differ.
std::vector<double> blender_deviation(const Rig& rig, const std::vector<int>& frames,
                                      const BlenderReport& report);

}  // namespace bsc::test
