// `meniscus run`: build the scene's Simulation and sinks, then hand each requested frame to
// every sink (preview, render, turntable, meshes, stats line), stepping between frames.
#pragma once

#include <filesystem>

#include "pipeline/progress.hpp"

#include "pipeline/frame_sink.hpp"
#include "pipeline/scene_desc.hpp"

namespace meniscus::pipeline {

struct RunOptions {
  std::filesystem::path output_dir;  ///< empty: out/<scene-name>
  int first_frame = 0;
  int last_frame = -1;  ///< inclusive; -1: the scene's last frame
  bool check = false;   ///< validate S after every pass; stop at the first defect
  bool quiet = false;
  bool verbose = false;
  bool progress_json = false;  ///< one JSON line per frame on stderr instead of the text progress
  /// Go on from the newest checkpoint of this scene's simulation (the frames after it), or from
  /// frame 0 when there is none yet; InputError when the checkpoints are another simulation's.
  bool resume = false;
};

/// The progress style the options ask for.
inline ProgressStyle progress_style(const RunOptions& o) {
  return o.quiet ? ProgressStyle::quiet : o.progress_json ? ProgressStyle::json : ProgressStyle::text;
}

struct RunResult {
  std::filesystem::path output_dir;
  int frames_written = 0;
  int last_written = -1;     ///< the last frame written (-1: none)
  bool interrupted = false;  ///< a stop was asked for (SIGINT, SIGTERM): the run ended after a whole frame
  int resumed_from = -1;     ///< the checkpoint's frame the simulation started from (-1: frame 0)
  int frames_simulated = 0;  ///< frame steps taken
  long substeps = 0;         ///< substeps of those steps
  std::filesystem::path checkpoint;  ///< the last checkpoint written (empty: none)
};

/// Frames before `first_frame` are simulated from the newest checkpoint before it (or frame 0)
/// and not written; a checkpoint is written every scene.output.checkpoint_every frames and at
/// the end of the run (pipeline/checkpoint).
/// Throws InputError for bad input found while building (mesh files, output folder, frame
/// range, checkpoints of another simulation with `resume`) and InvariantError when --check finds a defect. `extra_sinks` receive the frames
/// too, after the scene's own outputs and before the stats log (make_sinks).
RunResult run_scene(const SceneDesc& scene, const RunOptions& options, FrameSinks extra_sinks = {});

}  // namespace meniscus::pipeline
