// `meniscus run` (DESIGN.md "one frame, as data"): step the simulation, take the frame, hand it
// to every sink.
#include "pipeline/run_scene.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>
#include <utility>

#include "pipeline/checkpoint.hpp"
#include "pipeline/frame_stats.hpp"
#include "pipeline/initial_surfaces.hpp"
#include "pipeline/input_error.hpp"
#include "pipeline/output_files.hpp"
#include "pipeline/progress.hpp"
#include "pipeline/simulation.hpp"
#include "pipeline/stop_request.hpp"

namespace meniscus::pipeline {
namespace fs = std::filesystem;

namespace {

// The inclusive last frame to write; InputError when the range is not inside the scene.
int last_frame_of(const SceneDesc& scene, const RunOptions& opt) {
  const int last = opt.last_frame < 0 ? scene.time.frames - 1 : opt.last_frame;
  if (opt.first_frame < 0 || opt.first_frame > last || last >= scene.time.frames) {
    throw InputError("--frames " + std::to_string(opt.first_frame) + "-" + std::to_string(last) +
                     ": expected a range inside 0-" + std::to_string(scene.time.frames - 1));
  }
  return last;
}

// Where the simulation starts: the newest checkpoint of this simulation before the first frame
// to write (with --resume, the newest of all, and the frames after it are the ones to write).
std::optional<CheckpointFile> starting_checkpoint(const SceneDesc& scene, const RunOptions& opt,
                                                  const fs::path& out, int last_frame, int& first) {
  const std::vector<CheckpointFile> all = list_checkpoints(out);
  if (!opt.resume) return first > 0 ? newest_checkpoint(all, scene, first - 1) : std::nullopt;
  auto from = newest_checkpoint(all, scene, last_frame);
  if (!from && !all.empty()) throw InputError(mismatch_message(all, scene));
  if (from) first = std::max(first, from->frame + 1);
  return from;
}

}  // namespace

RunResult run_scene(const SceneDesc& scene, const RunOptions& opt, FrameSinks extra_sinks) {
  const int last_frame = last_frame_of(scene, opt);
  RunResult result;
  result.output_dir = opt.output_dir.empty() ? fs::path("out") / scene.name : opt.output_dir;
  // Output folders first: an unwritable one fails before the bodies are built.
  prepare_output_folder(result.output_dir);
  remove_stale_temp_files(result.output_dir);  // what a killed run was writing
  int first = opt.first_frame;
  const std::optional<CheckpointFile> from = starting_checkpoint(scene, opt, result.output_dir, last_frame, first);
  Progress progress(std::max(0, last_frame - first + 1), progress_style(opt));
  if (first > last_frame) {
    progress.message("frames up to " + std::to_string(last_frame) + " are done (" + from->path.string() + ")");
    result.resumed_from = from->frame;
    return result;
  }
  const FrameSinks sinks = make_sinks(scene, result.output_dir, std::move(extra_sinks));

  InitialSurfaces init = build_initial_surfaces(scene);
  for (const auto& w : init.warnings) progress.message("warning: " + w);
  Simulation simulation(scene, std::move(init), {.check = opt.check});
  if (from) {
    load_checkpoint(*from, simulation);
    result.resumed_from = from->frame;
    if (opt.verbose) progress.message("resumed from " + from->path.string());
  }
  int checkpointed = simulation.frame_index();  // frame 0 is the scene itself: never checkpointed
  const int every = scene.output.checkpoint_every;
  // Frames before `first` are simulated but not written: each frame depends on all before it.
  while (true) {
    const int k = simulation.frame_index();
    if (k >= first) {
      const Frame frame = simulation.frame();
      FrameStats stats = frame.stats;
      for (const auto& sink : sinks) sink->write(frame, stats);
      progress.update(++result.frames_written, frame.index, stats.seconds);
      result.last_written = frame.index;
      if (opt.verbose) progress.message(stats.to_json_line());
    }
    const bool end = k == last_frame;
    const bool stop = !end && stop_requested();  // between frames: everything written so far is whole
    // After the frame's files, so that a run resumed from here has every frame up to it.
    if ((end || stop || (every > 0 && k % every == 0)) && k != checkpointed) {
      result.checkpoint = write_checkpoint(result.output_dir, scene, simulation);
      checkpointed = k;
    }
    if (end) break;
    if (stop) {
      result.interrupted = true;
      break;
    }
    simulation.step();
    ++result.frames_simulated;
    result.substeps += simulation.last_substeps();
  }
  progress.finish();
  return result;
}

}  // namespace meniscus::pipeline
