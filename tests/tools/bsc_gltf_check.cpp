// bsc-gltf-check FILE...: the real-client checks of test_gltf_clients on any rig file we
// wrote (scripts/check-gltf.sh): the Khronos validator (fails on errors, and on warnings
// unless --allow-warnings) and Blender's import compared with the pipeline's skinning of
// the rig read back from the file, at the first, middle and last frame.
// Exit status: 0 all passed, 1 a check failed, 2 unusable input or a client is missing.
#include <cstring>
#include <iostream>

#include "errors.h"
#include "gltf_bones.h"
#include "gltf_clients.h"
#include "gltf_import.h"

namespace {

constexpr double kMaxBlenderDeviation = 1e-4;

bool check(const std::filesystem::path& file, bool allow_warnings) {
  bool ok = true;
  const bsc::Rig rig = bsc::import_rig_gltf(file);
  std::cout << file.string() << ": " << std::filesystem::file_size(file) << " bytes, "
            << rig.bind_mesh.num_vertices() << " vertices, " << rig.skeleton.size() << " joints, "
            << rig.frames.size() << " frames at " << rig.fps << " fps\n";

  const auto validator = bsc::test::run_gltf_validator(file);
  std::cout << "  validator: " << validator.summary << '\n' << validator.issues;
  if (validator.errors != 0 || (!allow_warnings && validator.warnings != 0)) ok = false;

  const auto frames = bsc::test::check_frames(rig);
  std::vector<double> times;
  for (int k : frames) times.push_back(k / rig.fps);
  const auto blender = bsc::test::run_blender_check(file, times);
  const int bones = rig.skeleton.size() + static_cast<int>(bsc::bone_layout(rig).ends.size());
  std::cout << "  blender: " << blender.armatures << " armature(s), " << blender.bones.size()
            << " bones (file: " << bones << " skin joints), " << blender.vertices
            << " vertices, action frames " << blender.frame_start << ".." << blender.frame_end
            << " at scene " << blender.scene_fps << " fps, " << blender.keys_min
            << " keys per curve, " << blender.seconds << " s\n";
  if (blender.armatures != 1 || static_cast<int>(blender.bones.size()) != bones) ok = false;
  if (!rig.frames.empty() && (blender.keys_min != static_cast<int>(rig.frames.size()) ||
                              blender.keys_max != static_cast<int>(rig.frames.size())))
    ok = false;
  if (blender.vertices != rig.bind_mesh.num_vertices()) {
    std::cout << "  blender: vertex count differs from the file's\n";
    return false;
  }
  const auto deviation = bsc::test::blender_deviation(rig, frames, blender);
  std::cout << "  blender vs pipeline skinning, max deviation / bbox diagonal:";
  for (size_t f = 0; f < frames.size(); ++f) {
    std::cout << " frame " << frames[f] << ": " << deviation[f];
    if (!(deviation[f] <= kMaxBlenderDeviation)) ok = false;
  }
  std::cout << (ok ? "\n  PASS\n" : "\n  FAIL\n");
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  bool allow_warnings = false;
  std::vector<std::filesystem::path> files;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--allow-warnings") == 0)
      allow_warnings = true;
    else if (argv[i][0] == '-') {
      std::cerr << "usage: bsc-gltf-check [--allow-warnings] FILE...\n";
      return 2;
    } else
      files.emplace_back(argv[i]);
  }
  if (files.empty()) {
    std::cerr << "usage: bsc-gltf-check [--allow-warnings] FILE...\n";
    return 2;
  }
  for (const auto& why :
       {bsc::test::gltf_validator_unavailable(), bsc::test::blender_unavailable()})
    if (why) {
      std::cerr << "bsc-gltf-check: " << *why << '\n';
      return 2;
    }
  bool ok = true;
  try {
    for (const auto& f : files) ok = check(f, allow_warnings) && ok;
  } catch (const bsc::InputError& e) {
    std::cerr << "bsc-gltf-check: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "bsc-gltf-check: " << e.what() << '\n';
    return 1;
  }
  return ok ? 0 : 1;
}
