// libFuzzer target for the skeleton file reader (read_skeleton, --source-skeleton).
#include <cstdint>

#include "errors.h"
#include "fuzz_input_file.h"
#include "skeleton.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto& path = bsc::fuzz::write_input(data, size, "json");
  try {
    std::vector<int> vertex_joint;
    const bsc::Skeleton s = bsc::read_skeleton(path, &vertex_joint);
    s.topological_order();  // a validated hierarchy must be walkable
    s.children();
  } catch (const bsc::InputError&) {
  }
  return 0;
}
