// libFuzzer target for skeletons.json (read_skeletons_json, rig_outputs.h).
#include <cstdint>

#include "errors.h"
#include "fuzz_input_file.h"
#include "rig_outputs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto& path = bsc::fuzz::write_input(data, size, "json");
  try {
    bsc::read_skeletons_json(path);
  } catch (const bsc::InputError&) {
  }
  return 0;
}
