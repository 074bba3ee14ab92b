// libFuzzer target for the header checks alone, in memory (fast): the first byte picks the
// format, the rest is the file.
#include <cstdint>
#include <string_view>

#include "errors.h"
#include "mesh_headers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* formats[] = {"off", "ply", "stl"};
  const std::string_view head(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    bsc::check_mesh_header("input", formats[data[0] % 3], head.substr(0, bsc::kMeshHeaderBytes), head.size(),
                           1'000'000);
  } catch (const bsc::InputError&) {
  }
  return 0;
}
