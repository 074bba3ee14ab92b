#pragma once
// Where the bundled assets are: $BSC_ASSETS, else an `assets/` beside or above the
// executable, else the source tree the viewer was built from.
#include <filesystem>
#include <optional>

namespace bsc::viewer {

// The assets directory holding `relative` (e.g. "cesiumman/frames"), or nullopt.
std::optional<std::filesystem::path> find_assets(const std::filesystem::path& executable,
                                                 const std::filesystem::path& relative);

// The running executable's path (/proc/self/exe), or `fallback` when unknown.
std::filesystem::path executable_path(const char* fallback);

}  // namespace bsc::viewer
