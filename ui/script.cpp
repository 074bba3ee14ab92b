#include "script.h"

#include <iostream>
#include <map>
#include <sstream>

#include "errors.h"
#include "stopwatch.h"
#include "viewer.h"

namespace bsc::viewer {
namespace {

// Command -> (minimum, maximum) argument counts.
const std::map<std::string, std::pair<int, int>>& grammar() {
  static const std::map<std::string, std::pair<int, int>> g = {
      {"wait", {1, 1}},         {"wait-ready", {0, 1}}, {"wait-idle", {0, 0}},
      {"run", {0, 0}},          {"cancel", {0, 0}},     {"scrub", {1, 1}},
      {"play", {0, 0}},         {"pause", {0, 0}},      {"mode", {1, 1}},
      {"color", {1, 1}},        {"select", {1, 1}},     {"expect-frame", {1, 1}},
      {"expect-state", {1, 1}}, {"screenshot", {1, 1}}, {"quit", {0, 0}},
      {"open", {1, 1000}},      {"export", {1, 1}},     {"frame", {0, 0}}};
  return g;
}

bool is_integer(const std::string& s) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

constexpr auto kWaitLimit = std::chrono::seconds(120);

}  // namespace

std::vector<ScriptCommand> parse_script(const std::string& text) {
  std::vector<ScriptCommand> out;
  std::stringstream all(text);
  for (std::string part; std::getline(all, part, ';');) {
    std::istringstream words(part);
    ScriptCommand c;
    if (!(words >> c.name)) continue;
    for (std::string w; words >> w;) c.args.push_back(w);
    const auto it = grammar().find(c.name);
    if (it == grammar().end()) throw InputError("--script", "unknown command '" + c.name + "'");
    const int n = static_cast<int>(c.args.size());
    if (n < it->second.first || n > it->second.second)
      throw InputError("--script", "wrong number of arguments for '" + c.name + "'");
    const bool numeric = c.name == "wait" || c.name == "wait-ready" || c.name == "scrub" ||
                         c.name == "select" || c.name == "expect-frame";
    if (numeric && n == 1 && !is_integer(c.args[0]))
      throw InputError("--script",
                       "'" + c.name + "' needs a non-negative integer, got '" + c.args[0] + "'");
    if (c.name == "mode") parse_display_mode(c.args[0]);  // throws on a bad name
    if (c.name == "color" && c.args[0] != "plain" && c.args[0] != "correspondence")
      throw InputError("--script", "color is plain or correspondence");
    out.push_back(std::move(c));
  }
  return out;
}

ScriptRunner::ScriptRunner(std::vector<ScriptCommand> commands) : commands_(std::move(commands)) {}

std::optional<std::string> ScriptRunner::take_screenshot_request() {
  auto s = std::move(screenshot_);
  screenshot_.reset();
  return s;
}

ScriptRunner::Step ScriptRunner::step(Viewer& viewer) {
  if (frames_left_ > 0) {
    --frames_left_;
    return Step::Continue;
  }
  while (next_ < commands_.size()) {
    const ScriptCommand& c = commands_[next_];
    const std::string arg = c.args.empty() ? "" : c.args[0];
    const WorkerStatus status = viewer.worker().status();
    if (c.name == "wait-ready" || c.name == "wait-idle") {
      if (!waiting_) {
        waiting_ = true;
        wait_start_ = Clock::now();
      }
      bool done = false;
      if (c.name == "wait-idle") {
        done = !status.active();
      } else {
        const int want = arg.empty() ? viewer.frame_count() : std::stoi(arg);
        done = status.frames_ready >= std::min(want, viewer.frame_count()) || !status.active();
      }
      if (!done) {
        if (Clock::now() - wait_start_ > kWaitLimit) {
          std::cout << "script: " << c.name << " timed out" << std::endl;
          return Step::Failed;
        }
        return Step::Continue;
      }
      waiting_ = false;
      if (c.name == "wait-idle")
        std::cout << "script: idle (" << to_string(status.state) << ") after "
                  << ms_since(wait_start_) << " ms, " << ms_since(cancel_time_)
                  << " ms after the last cancel" << std::endl;
      else
        std::cout << "script: " << status.frames_ready << " frames ready" << std::endl;
    } else if (c.name == "export") {
      if (!waiting_) {
        if (!viewer.export_rig(arg)) {
          std::cout << "script: export not started: " << viewer.exporter().status() << std::endl;
          return Step::Failed;
        }
        waiting_ = true;
        wait_start_ = Clock::now();
      }
      if (viewer.exporter().busy()) {
        if (Clock::now() - wait_start_ > kWaitLimit) {
          std::cout << "script: export timed out" << std::endl;
          return Step::Failed;
        }
        return Step::Continue;
      }
      waiting_ = false;
      std::cout << "script: " << viewer.exporter().status() << std::endl;
      if (!viewer.exporter().succeeded()) return Step::Failed;
    } else if (c.name == "wait") {
      ++next_;
      frames_left_ = std::stoi(arg);
      std::cout << "script: wait " << frames_left_ << std::endl;
      if (frames_left_ > 0) {
        --frames_left_;
        return Step::Continue;
      }
      continue;
    } else if (c.name == "open") {
      viewer.open_paths(c.args);  // what dropping these paths onto the window does
      std::cout << "script: open"
                << (viewer.message().empty() ? "" : " failed: " + viewer.message()) << std::endl;
    } else if (c.name == "run") {
      viewer.run_pipeline();
      std::cout << "script: run" << std::endl;
    } else if (c.name == "cancel") {
      cancel_time_ = Clock::now();
      viewer.cancel_pipeline();
      std::cout << "script: cancel" << std::endl;
    } else if (c.name == "scrub") {
      viewer.set_frame(std::stoi(arg));
      std::cout << "script: scrub " << viewer.playback().frame << std::endl;
    } else if (c.name == "play" || c.name == "pause") {
      viewer.playback().playing = c.name == "play";
      std::cout << "script: " << c.name << std::endl;
    } else if (c.name == "mode") {
      viewer.settings().mode = parse_display_mode(arg);
    } else if (c.name == "color") {
      viewer.settings().color = arg == "plain" ? ColorMode::Plain : ColorMode::Correspondence;
    } else if (c.name == "frame") {
      viewer.reframe();
    } else if (c.name == "select") {
      viewer.select_joint(std::stoi(arg));
    } else if (c.name == "expect-frame") {
      const FrameResult* shown = viewer.shown_frame();
      const int want = std::stoi(arg);
      if (!shown || shown->index != want) {
        std::cout << "script: expected frame " << want << " on screen, got "
                  << (shown ? std::to_string(shown->index) : std::string("none")) << std::endl;
        return Step::Failed;
      }
      std::cout << "script: frame " << want << " on screen" << std::endl;
    } else if (c.name == "expect-state") {
      if (arg != to_string(status.state)) {
        std::cout << "script: expected the pipeline " << arg << ", it is "
                  << to_string(status.state) << std::endl;
        return Step::Failed;
      }
      std::cout << "script: pipeline " << arg << std::endl;
    } else if (c.name == "screenshot") {
      screenshot_ = arg;
      ++next_;
      return Step::Continue;  // captured after this frame renders
    } else if (c.name == "quit") {
      std::cout << "script: quit" << std::endl;
      return Step::Quit;
    }
    ++next_;
  }
  std::cout << "script: done" << std::endl;
  return Step::Quit;
}

}  // namespace bsc::viewer
