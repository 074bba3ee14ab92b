#include "assets.h"

#include <cstdlib>
#include <system_error>

namespace bsc::viewer {

std::optional<std::filesystem::path> find_assets(const std::filesystem::path& executable,
                                                 const std::filesystem::path& relative) {
  namespace fs = std::filesystem;
  std::error_code ec;
  auto holds = [&](const fs::path& dir) { return fs::exists(dir / relative, ec); };
  if (const char* env = std::getenv("BSC_ASSETS"); env && *env) {
    if (holds(env)) return fs::path(env);
  }
  fs::path dir = fs::weakly_canonical(executable, ec).parent_path();
  for (int up = 0; up < 5 && !dir.empty(); ++up) {
    if (holds(dir / "assets")) return dir / "assets";
    if (holds(dir / "share" / "bsc-rig" / "assets")) return dir / "share" / "bsc-rig" / "assets";
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
#ifdef BSC_SOURCE_DIR
  if (holds(fs::path(BSC_SOURCE_DIR) / "assets")) return fs::path(BSC_SOURCE_DIR) / "assets";
#endif
  return std::nullopt;
}

std::filesystem::path executable_path(const char* fallback) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(fallback ? fallback : "") : self;
}

}  // namespace bsc::viewer
