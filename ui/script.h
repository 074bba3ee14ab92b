#pragma once
// Test mode: `bsc-viewer --script "cmd; cmd; ..."` drives the viewer one rendered frame at a
// time, so a test can exercise the real window (load, run, scrub, cancel) and exit.
//
//   wait N             render N frames
//   wait-ready [K]     until K frames (default: all) are processed (fails after 120 s)
//   wait-idle          until the pipeline is idle; prints how long it took
//   open PATH...       as if the paths were dropped onto the window
//   run | cancel       start the pipeline again | cancel it
//   scrub I            show frame I          play | pause
//   mode M             target | skinned | side | overlay
//   color C            plain | correspondence
//   select J           select joint J        frame    frame the scene again (key F)
//   expect-frame I     fail unless frame I is the one drawn
//   expect-state S     fail unless the pipeline is S (finished, cancelled, failed, idle)
//   screenshot PATH    write the next rendered frame as PNG
//   export PATH        export the ready frames as a rigged glTF; waits for it, fails if it fails
//   quit               exit 0 (also at the end of the script)
#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace bsc::viewer {

class Viewer;

struct ScriptCommand {
  std::string name;
  std::vector<std::string> args;
};

// Throws InputError naming the bad command.
std::vector<ScriptCommand> parse_script(const std::string& text);

class ScriptRunner {
 public:
  enum class Step { Continue, Quit, Failed };
  explicit ScriptRunner(std::vector<ScriptCommand> commands);
  bool empty() const { return commands_.empty(); }
  // Runs commands until one needs frames to pass; call once before every rendered frame.
  Step step(Viewer& viewer);
  // Set by `screenshot`: capture the frame about to be rendered, then clear it.
  std::optional<std::string> take_screenshot_request();

 private:
  using Clock = std::chrono::steady_clock;
  std::vector<ScriptCommand> commands_;
  size_t next_ = 0;
  int frames_left_ = 0;   // of the current `wait`
  bool waiting_ = false;  // inside wait-ready / wait-idle / export
  Clock::time_point wait_start_;
  Clock::time_point cancel_time_;
  std::optional<std::string> screenshot_;
};

}  // namespace bsc::viewer
