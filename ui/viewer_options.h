#pragma once
// The bsc-viewer command line.
#include <string>
#include <vector>

#include "pipeline_worker.h"

namespace bsc::viewer {

struct ViewerOptions {
  std::string source;               // empty: the first frame (or the bundled default)
  std::vector<std::string> frames;  // directories, globs or files; empty: the default
  std::string skeleton;             // given source skeleton (pipeline option)
  int threads = 0;                  // frame workers; 0: every core but one
  bool as_points = false;           // frames read as point sets (faces dropped)
  bool open_holes = false;          // frame meshes matched with their holes left open
  int match_vertices = JobOptions{}.matching_vertices;  // 0: full resolution
  bool headless = false;
  std::string headless_api = "auto";  // auto | egl | osmesa
  int frame = 0;                      // frame shown first (and in --screenshot)
  std::string screenshot;             // headless: write this PNG and exit
  int width = 1280;
  int height = 720;
  bool no_ui = false;                // render the scene without panels
  int bench = 0;                     // render this many frames while scrubbing, print timings
  bool bench_while_running = false;  // benchmark while the pipeline works (else after it)
  std::string script;                // test mode: commands separated by ';' (script.h)
  int frames_to_run = 0;             // test mode: quit after this many rendered frames
  int synthetic_rig = 0;             // joints of a stand-in rig when the pipeline has none
  int samples = 0;                   // multisampling (0: off; it doubles llvmpipe's cost)
  std::string mode = "side";         // target | skinned | side | overlay
  bool vsync = true;
};

// Parses the command line. Returns the exit code when the program should stop right away
// (0 after --help, 2 on a usage error, with the message printed), else -1.
int parse_viewer_options(int argc, char** argv, ViewerOptions& options);

// The run the options ask for: frames expanded (expand_sequence), the source defaulted to
// the first frame, the bundled sequence when neither is given. Throws InputError naming
// what is missing or unusable.
RunRequest resolve_run_request(const ViewerOptions& options, const std::string& executable);

}  // namespace bsc::viewer
