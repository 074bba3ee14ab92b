#include "viewer_options.h"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <regex>

#include "assets.h"
#include "errors.h"
#include "mesh_io.h"
#include "sequence.h"

namespace bsc::viewer {

int parse_viewer_options(int argc, char** argv, ViewerOptions& o) {
  CLI::App app{"bsc-viewer: the BSC Rig pipeline in an interactive OpenGL viewer"};
  app.set_version_flag("--version", std::string("bsc-viewer ") + BSC_VERSION);
  app.add_option("--source", o.source, "Source mesh (default: the first frame)");
  app.add_option("--frames", o.frames, "Frames: directories, globs or files (natural order)");
  app.add_option("--skeleton", o.skeleton, "Source skeleton file instead of extraction")
      ->check(CLI::ExistingFile);
  app.add_option("--threads", o.threads, "Frame workers (0: every core but one)")
      ->check(CLI::Range(0, 256));
  app.add_flag("--as-points", o.as_points, "Read the frames as point sets (their faces dropped)");
  app.add_flag("--open-holes", o.open_holes,
               "Match source and frame meshes with holes as they are (default: with their holes "
               "capped)");
  app.add_option("--match-vertices", o.match_vertices,
                 "Match meshes with more vertices than N as decimated copies of about N (shown "
                 "as the copies; default " +
                     std::to_string(JobOptions{}.matching_vertices) +
                     "; 0: every mesh at its own resolution)")
      ->check(CLI::Range(0LL, kMaxFileVertices))
      ->check(CLI::Validator(
          [](std::string& value) {
            return std::stoll(value) == 0 || std::stoll(value) >= JobOptions::kMinMatchingVertices
                       ? std::string()
                       : "0 or a count of at least " +
                             std::to_string(JobOptions::kMinMatchingVertices);
          },
          "0 or >= " + std::to_string(JobOptions::kMinMatchingVertices)));
  app.add_flag("--headless", o.headless, "No window: render off-screen (EGL, else OSMesa)");
  app.add_option("--headless-api", o.headless_api, "Force the headless OpenGL: auto, egl, osmesa")
      ->check(CLI::IsMember({"auto", "egl", "osmesa"}));
  app.add_option("--frame", o.frame, "Frame to show (and to capture with --screenshot)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--screenshot", o.screenshot,
                 "Headless: wait for the pipeline, write this PNG, exit");
  std::string size;
  app.add_option("--size", size, "Window or image size WxH (default 1280x720)");
  app.add_flag("--no-ui", o.no_ui, "Render the scene without the panels");
  app.add_option("--bench", o.bench, "Render N frames while scrubbing; print median and p99 ms")
      ->check(CLI::Range(1, 1000000));
  app.add_flag("--bench-while-running", o.bench_while_running,
               "Benchmark while the pipeline runs (re-running the frames) instead of after it");
  app.add_option("--script", o.script, "Test mode: commands separated by ';' (see README)");
  app.add_option("--frames-to-run", o.frames_to_run, "Test mode: quit after N rendered frames")
      ->check(CLI::Range(1, 100000000));
  app.add_option("--synthetic-rig", o.synthetic_rig,
                 "Stand-in skeleton of N joints while the pipeline gives none (display only)")
      ->check(CLI::Range(0, 1024));
  app.add_option("--samples", o.samples, "Multisampling (0: off)")
      ->check(CLI::IsMember({0, 2, 4, 8}));
  app.add_option("--mode", o.mode, "Display: target, skinned, side (by side), overlay")
      ->check(CLI::IsMember({"target", "skinned", "side", "overlay"}));
  app.add_flag("!--no-vsync", o.vsync, "Window: do not wait for the display's refresh");
  try {
    app.parse(argc, argv);
    if (!size.empty()) {
      std::smatch m;
      static const std::regex pattern(R"((\d{1,5})x(\d{1,5}))");
      if (!std::regex_match(size, m, pattern))
        throw CLI::ValidationError("--size", "expected WxH such as 1280x720, got '" + size + "'");
      o.width = std::stoi(m[1]);
      o.height = std::stoi(m[2]);
      if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
        throw CLI::ValidationError("--size", "each side must be within 16..8192");
    }
    if (o.bench_while_running && o.bench == 0)
      throw CLI::ValidationError("--bench-while-running", "needs --bench N");
    if (o.headless && o.screenshot.empty() && o.bench == 0 && o.script.empty())
      throw CLI::ValidationError("--headless", "needs --screenshot, --bench or --script");
    if (!o.screenshot.empty() && !o.headless)
      throw CLI::ValidationError(
          "--screenshot", "is for --headless (use the script's screenshot command in a window)");
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return -1;
}

RunRequest resolve_run_request(const ViewerOptions& o, const std::string& executable) {
  namespace fs = std::filesystem;
  RunRequest request;
  std::vector<std::string> frame_args = o.frames;
  std::string source = o.source;
  if (frame_args.empty() && source.empty()) {
    const auto assets = find_assets(executable, "cesiumman/frames");
    if (!assets)
      throw InputError("",
                       "the bundled default sequence (assets/cesiumman/frames) was not found; "
                       "set BSC_ASSETS or give --source and --frames");
    frame_args = {(*assets / "cesiumman" / "frames").string()};
    source = (*assets / "cesiumman" / "frames" / "frame_000.obj").string();
  }
  if (frame_args.empty()) frame_args = {source};
  for (const auto& path : expand_sequence(frame_args)) request.frames.push_back(path.string());
  if (source.empty()) source = request.frames.front();
  std::error_code ec;
  if (!fs::exists(source, ec)) throw InputError(source, "no such file");
  if (fs::is_directory(source, ec)) throw InputError(source, "is a directory, not a mesh file");
  if (!fs::is_regular_file(source, ec)) throw InputError(source, "not a regular file");
  std::string extension = fs::path(source).extension().string();
  if (!extension.empty()) extension.erase(0, 1);
  for (auto& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!is_supported_mesh_extension(extension))
    throw InputError(source, "unknown mesh format '." + extension + "'");
  if (o.frame >= static_cast<int>(request.frames.size()))
    throw InputError("", "--frame " + std::to_string(o.frame) + " is past the last frame (" +
                             std::to_string(request.frames.size()) + " frames)");
  request.source = source;
  request.job.threads = o.threads;
  request.job.frames_as_points = o.as_points;
  request.job.cap_holes = !o.open_holes;
  request.job.matching_vertices = o.match_vertices;
  request.job.source_skeleton_file = o.skeleton;
  request.first_frame = o.frame;
  return request;
}

}  // namespace bsc::viewer
