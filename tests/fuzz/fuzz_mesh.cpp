// libFuzzer target for one mesh format (BSC_FUZZ_EXTENSION: obj, off, ply, stl, xyz): the
// header checks, OpenMesh's reader behind them and validation. Bad input may only ever
// raise InputError.
#include <cstdint>

#include "errors.h"
#include "fuzz_input_file.h"
#include "mesh_io.h"
#include "validation.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto& path = bsc::fuzz::write_input(data, size, BSC_FUZZ_EXTENSION);
  try {
    // A small vertex limit keeps every input's memory bounded (the limit is part of what
    // is tested).
    const bsc::RawMesh raw = bsc::read_raw_mesh(path, 200'000);
    bsc::inspect_mesh(raw, path.string());
    bsc::LoadOptions options;
    options.max_vertices = 200'000;
    bsc::clean_mesh(raw, path.string(), options);
  } catch (const bsc::InputError&) {
  }
  return 0;
}
