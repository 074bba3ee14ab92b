// bsc export DIR: re-exports the rig of a previous `bsc rig` run (DIR/rig.glb) with other
// options: frame rate, glTF JSON or binary, a range of frames.
#include <charconv>
#include <cmath>
#include <iostream>

#include "commands.h"
#include "errors.h"
#include "gltf_export.h"
#include "gltf_import.h"

namespace bsc::cli {
namespace {

constexpr const char* kFramesHelp =
    "Frames to keep, A:B = input frames A, A+1, ..., B-1 (0-based, A inclusive, B exclusive, "
    "like a Python slice without negatives); A or B may be left out (':B' from the first, "
    "'A:' to the last). The kept frames are re-timed from t = 0";

struct FrameRange {
  int begin = 0;
  int end = 0;
};

// Parses "A:B" against `count` frames; throws InputError on malformed or empty ranges.
FrameRange parse_frame_range(const std::string& text, int count) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos)
    throw InputError("", "--frames '" + text + "': expected A:B (for example 0:10, 5:, :20)");
  auto parse = [&](const std::string& part, int fallback) {
    if (part.empty()) return fallback;
    int value = 0;
    const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (ec != std::errc() || ptr != part.data() + part.size() || value < 0)
      throw InputError("", "--frames '" + text + "': '" + part +
                               "' is not a frame index (a non-negative integer)");
    return value;
  };
  FrameRange r{parse(text.substr(0, colon), 0), parse(text.substr(colon + 1), count)};
  if (r.end > count)
    throw InputError("", "--frames '" + text + "': the rig has " + std::to_string(count) +
                             " frames (0.." + std::to_string(count - 1) + ")");
  if (r.begin >= r.end) throw InputError("", "--frames '" + text + "' selects no frame");
  return r;
}

void add_export_command(CLI::App& app, CommandRun& run) {
  auto* cmd = app.add_subcommand(
      "export", "Re-export the rig of a previous `bsc rig` run (DIR/rig.glb) with other options");
  struct Options {
    std::string dir;
    std::string out;
    double fps = 0;
    bool fps_given = false;
    std::string format;
    std::string frames;
  };
  auto opts = std::make_shared<Options>();
  cmd->add_option("DIR", opts->dir, "Output directory of `bsc rig` (holds rig.glb)")->required();
  cmd->add_option("--out", opts->out,
                  "Output file (default DIR/rig.gltf for gltf, DIR/rig.export.glb for glb: the "
                  "input is only replaced when named here)");
  cmd->add_option("--fps", opts->fps, "Frame rate of the animation (default: the rig's)")
      ->each([opts](const std::string&) { opts->fps_given = true; });
  cmd->add_option("--format", opts->format,
                  "glb (one binary file) or gltf (JSON + .bin beside it); default: by the --out "
                  "extension, else gltf")
      ->check(CLI::IsMember({"glb", "gltf"}));
  cmd->add_option("--frames", opts->frames, kFramesHelp);
  cmd->callback([&run, opts] {
    run = [opts] {
      const std::filesystem::path dir = opts->dir;
      std::error_code ec;
      if (!std::filesystem::is_directory(dir, ec)) throw InputError(opts->dir, "not a directory");
      const std::filesystem::path input = dir / "rig.glb";
      if (!std::filesystem::exists(input, ec))
        throw InputError(input.string(),
                         "no such file (run `bsc rig` with this output directory first)");
      if (opts->fps_given && !(std::isfinite(opts->fps) && opts->fps > 0))
        throw InputError("", "--fps must be a positive number of frames per second");

      GltfFormat format = GltfFormat::kAuto;
      if (opts->format == "glb") format = GltfFormat::kGlb;
      if (opts->format == "gltf") format = GltfFormat::kGltf;
      std::filesystem::path out = opts->out;
      if (out.empty()) {
        out = dir / (format == GltfFormat::kGlb ? "rig.export.glb" : "rig.gltf");
        if (format == GltfFormat::kAuto) format = GltfFormat::kGltf;
      }
      format = resolve_gltf_format(out, format);

      Rig rig = import_rig_gltf(input);
      if (!opts->frames.empty()) {
        const FrameRange range =
            parse_frame_range(opts->frames, static_cast<int>(rig.frames.size()));
        rig.frames =
            std::vector<RigFrame>(rig.frames.begin() + range.begin, rig.frames.begin() + range.end);
      }
      if (opts->fps_given) rig.fps = opts->fps;
      export_rig_gltf(rig, out, {format});
      std::cout << "wrote " << out.string();
      if (format == GltfFormat::kGltf)
        std::cout << " and " << std::filesystem::path(out).replace_extension(".bin").string();
      std::cout << " (" << rig.skeleton.size() << " joints, " << rig.frames.size() << " frames at "
                << rig.fps << " fps)\n";
      return 0;
    };
  });
}

}  // namespace

BSC_REGISTER_COMMAND(40, add_export_command);

}  // namespace bsc::cli
