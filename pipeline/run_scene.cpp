// `meniscus run` (DESIGN.md "one frame, as data"): step the simulation, take the frame, hand it
// to every sink.
#include "pipeline/run_scene.hpp"

#include <string>
#include <utility>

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

}  // namespace

RunResult run_scene(const SceneDesc& scene, const RunOptions& opt, FrameSinks extra_sinks) {
  const int last_frame = last_frame_of(scene, opt);
  RunResult result;
  result.output_dir = opt.output_dir.empty() ? fs::path("out") / scene.name : opt.output_dir;
  // Output folders first: an unwritable one fails before the bodies are built.
  prepare_output_folder(result.output_dir);
  const FrameSinks sinks = make_sinks(scene, result.output_dir, std::move(extra_sinks));

  Progress progress(last_frame - opt.first_frame + 1, progress_style(opt));
  InitialSurfaces init = build_initial_surfaces(scene);
  for (const auto& w : init.warnings) progress.message("warning: " + w);
  Simulation simulation(scene, std::move(init), {.check = opt.check});
  // Frames before first_frame are simulated but not written: each frame depends on all before it.
  while (true) {
    if (simulation.frame_index() >= opt.first_frame) {
      const Frame frame = simulation.frame();
      FrameStats stats = frame.stats;
      for (const auto& sink : sinks) sink->write(frame, stats);
      progress.update(++result.frames_written, frame.index, stats.seconds);
      result.last_written = frame.index;
      if (opt.verbose) progress.message(stats.to_json_line());
    }
    if (simulation.frame_index() == last_frame) break;
    if (stop_requested()) {  // between frames: everything written so far is whole
      result.interrupted = true;
      break;
    }
    simulation.step();
  }
  progress.finish();
  return result;
}

}  // namespace meniscus::pipeline
