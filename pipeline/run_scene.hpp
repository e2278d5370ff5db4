// The frame loop: build the scene, advance the tracker substep by substep, and write each
// requested frame's preview PNG, per-material PLY meshes and stats line.
#pragma once

#include <filesystem>

#include "pipeline/scene_desc.hpp"

namespace meniscus::pipeline {

struct RunOptions {
  std::filesystem::path output_dir;  ///< empty: out/<scene-name>
  int first_frame = 0;
  int last_frame = -1;  ///< inclusive; -1: the scene's last frame
  bool check = false;   ///< validate S after every pass; stop at the first defect
  bool quiet = false;
  bool verbose = false;
};

struct RunResult {
  std::filesystem::path output_dir;
  int frames_written = 0;
};

/// Throws InputError for bad input found while building (mesh files, output folder, frame
/// range) and InvariantError when --check finds a defect.
RunResult run_scene(const SceneDesc& scene, const RunOptions& options);

}  // namespace meniscus::pipeline
