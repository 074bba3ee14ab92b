// libFuzzer target for the glTF importer (import_rig_gltf, `bsc export`): binary .glb.
#include <cstdint>

#include "errors.h"
#include "fuzz_input_file.h"
#include "gltf_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto& path = bsc::fuzz::write_input(data, size, "glb");
  try {
    bsc::import_rig_gltf(path);
  } catch (const bsc::InputError&) {
  }
  return 0;
}
