// bsc rig: the main job. Source skeleton, correspondence to every frame, transferred
// skeletons, rig; writes skeletons.json, report.json and rig.glb to --out.
#include <charconv>
#include <iostream>

#include "cli_support.h"
#include "commands.h"
#include "rig_job.h"
#include "sequence.h"

namespace bsc::cli {
namespace {

void add_rig_command(CLI::App& app, CommandRun& run) {
  auto* cmd = app.add_subcommand("rig", "Consistent skeletons and a rig for a pose sequence");
  struct Options {
    std::string source;
    std::vector<std::string> frames;
    std::string out;
    std::string source_skeleton;
    double fps = 30.0;
    int threads = 0;
    bool keep_order = false;
    bool as_points = false;
    bool open_holes = false;
    bool quiet = false;
    long long max_vertices = kDefaultMaxVertices;
    std::string joint_pivots = "extracted";
    int rig_rounds = JobOptions{}.rig_rounds;
    int helper_bones = JobOptions{}.helper_bones.per_region;
    int keyframes = JobOptions{}.keyframe_stride;
    int match_vertices = JobOptions{}.matching_vertices;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--source", o->source, "Source pose mesh (the skeleton is extracted from it)")
      ->required();
  cmd->add_option(
         "--frames", o->frames,
         "Frames (meshes or point sets): a directory, a glob or a list of files (natural order)")
      ->required()
      ->expected(1, -1);
  cmd->add_option("--out", o->out, "Output directory (created if needed)")->required();
  cmd->add_option(
      "--source-skeleton", o->source_skeleton,
      "Use this skeleton ({\"joints\": [{name, parent, position}]}) instead of extracting one");
  cmd->add_option("--fps", o->fps, "Frames per second of the animation")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threads", o->threads, "Worker threads (0: every core)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--keep-order", o->keep_order,
                "Keep --frames in the given order instead of natural order");
  cmd->add_flag("--as-points", o->as_points,
                "Read the frames as point sets (their faces dropped); frames without faces are "
                "point sets anyway");
  cmd->add_flag(
      "--open-holes", o->open_holes,
      "Match source and frame meshes with holes as they are, instead of with their "
      "holes capped (the default: a hole's rim otherwise pulls the registration into it)");
  cmd->add_flag("--quiet", o->quiet, "No progress line");
  cmd->add_option("--joint-pivots", o->joint_pivots,
                  "Move the rig's joints to the points their bones turn about over the sequence: "
                  "never, extracted (only an extracted skeleton; default) or always")
      ->check(CLI::IsMember({"never", "extracted", "always"}));
  cmd->add_option("--rig-rounds", o->rig_rounds,
                  "Times every frame is mapped again from where the assembled rig places it and "
                  "the rig assembled again (0: none; default 2; each round costs about 0.4 s of "
                  "CPU per frame; from the second on, a round that fits the rig to its maps no "
                  "closer than the last is undone and ends the rounds)")
      ->check(CLI::Range(0, 10));
  cmd->add_option(
         "--helper-bones", o->helper_bones,
         "Helper bones per skeleton region added to the rig.glb skin (free bones fitted to "
         "the frames' surfaces; skeletons.json keeps the skeleton's joints; 0: none)")
      ->check(CLI::Range(0, 4));
  cmd->add_option("--keyframes", o->keyframes,
                  "Find every Nth frame (and the last) on its own and register the frames "
                  "between two similar keyframes from the keyframes' rig, posed between them "
                  "(faster on an ordered sequence; a frame that aligns poorly so, or that lies "
                  "between keyframes far apart in pose, is found on its own; 0 or 1: every "
                  "frame on its own)")
      ->check(CLI::Range(0, 100));
  cmd->add_option("--match-vertices", o->match_vertices,
                  "Match meshes with more vertices than N (source and frames) as decimated copies "
                  "of about N vertices, and bind the rig to the full source (its weights "
                  "interpolated): faster on large meshes (default " +
                      std::to_string(JobOptions{}.matching_vertices) +
                      "; 0: every mesh at its own resolution)")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            long long n = -1;
            const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), n);
            const bool whole = error == std::errc() && end == value.data() + value.size();
            return whole && (n == 0 ||
                             (n >= JobOptions::kMinMatchingVertices && n <= kMaxFileVertices))
                       ? std::string()
                       : "0 or a count of at least " +
                             std::to_string(JobOptions::kMinMatchingVertices) +
                             " (a coarser copy loses the limbs)";
          },
          "0 or >= " + std::to_string(JobOptions::kMinMatchingVertices)));
  add_max_vertices_option(cmd, o->max_vertices);
  cmd->callback([&run, o] {
    run = [o] {
      JobOptions options;
      options.threads = o->threads;
      options.fps = o->fps;
      options.source_skeleton_file = o->source_skeleton;
      options.load.max_vertices = o->max_vertices;
      options.frames_as_points = o->as_points;
      options.cap_holes = !o->open_holes;
      options.rig_rounds = o->rig_rounds;
      options.helper_bones.per_region = o->helper_bones;
      options.keyframe_stride = o->keyframes;
      options.matching_vertices = o->match_vertices;
      options.joint_pivots = o->joint_pivots == "never"    ? JobOptions::JointPivots::Never
                             : o->joint_pivots == "always" ? JobOptions::JointPivots::Always
                                                           : JobOptions::JointPivots::Extracted;
      RigJobInput input;
      input.source = o->source;
      input.frames = expand_sequence(o->frames, o->keep_order);
      input.out_dir = o->out;
      ProgressLine progress(!o->quiet);
      const auto summary = run_rig_job(input, options, interrupt_token(), progress.callback());
      progress.finish();
      for (const auto& skipped : summary.skipped)
        std::cerr << "bsc rig: skipped " << skipped << '\n';
      if (!summary.recovered.empty())
        std::cerr
            << "bsc rig: " << summary.recovered.size()
            << " frame(s) whose own correspondence failed were found from a neighbouring frame"
               " (report.json: recovered_from_neighbours)\n";
      std::cout << "rigged " << summary.frames_done << " of " << summary.frames_total
                << " frames in " << summary.wall_seconds << " s\n";
      for (const auto& path : summary.written) std::cout << "  wrote " << path << '\n';
      return 0;
    };
  });
}

}  // namespace

BSC_REGISTER_COMMAND(40, add_rig_command);

}  // namespace bsc::cli
