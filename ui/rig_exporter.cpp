#include "rig_exporter.h"

#include "errors.h"
#include "gltf_export.h"
#include "parallel.h"

namespace bsc::viewer {

RigExporter::~RigExporter() {
  cancel();
  if (thread_.joinable()) thread_.join();
}

bool RigExporter::start(std::shared_ptr<const SourceResult> source,
                        std::vector<std::shared_ptr<const FrameResult>> frames, JobOptions options,
                        std::filesystem::path out) {
  if (busy_ || !source) return false;
  std::erase_if(frames, [](const auto& f) { return !f || !f->ok(); });
  if (frames.empty() || source->skeleton.size() == 0) {
    set_status("nothing to export yet: no frame is ready", false);
    return false;
  }
  if (thread_.joinable()) thread_.join();  // the previous export has finished (not busy)
  {
    std::lock_guard lock(mutex_);
    cancel_ = std::make_shared<CancelToken>();
  }
  busy_ = true;
  set_status("exporting " + std::to_string(frames.size()) + " frames ...", false);
  thread_ = std::thread([this, source = std::move(source), frames = std::move(frames),
                         options = std::move(options), out = std::move(out), cancel = cancel_] {
    try {
      // The rig rounds of `bsc rig` (JobOptions::rig_rounds), so both export the same kind of rig.
      auto used = frames;
      int round = 0;
      const auto show_round = [this, &round](const StageProgress& p) {
        if (p.stage == "rig registration" && p.done == 0)
          set_status("exporting: rig round " + std::to_string(++round) + " ...", false);
      };
      const Rig rig = rig_with_rounds(*source, used, options, *cancel, show_round);
      cancel->throw_if_cancelled();
      if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
      export_rig_gltf(rig, out);
      set_status("wrote " + out.string() + " (" + std::to_string(rig.frames.size()) + " frames)",
                 true);
    } catch (const Cancelled&) {
      set_status("export cancelled; nothing was written", false);
    } catch (const std::exception& e) {
      set_status(std::string("export failed: ") + e.what(), false);
    }
    busy_ = false;
  });
  return true;
}

void RigExporter::cancel() {
  std::lock_guard lock(mutex_);
  if (cancel_) cancel_->cancel();
}

void RigExporter::wait() {
  if (thread_.joinable()) thread_.join();
}

std::string RigExporter::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

void RigExporter::set_status(std::string text, bool ok) {
  std::lock_guard lock(mutex_);
  status_ = std::move(text);
  succeeded_ = ok;
}

}  // namespace bsc::viewer
