// `meniscus farm`: a Slurm batch script that renders a range of frames from a run's mesh cache
// as an array job (one task per chunk of frames, each `meniscus render` on its chunk) and makes
// the video in a final task that depends on the array. Simulation stays one sequential job:
// with `simulate`, a first job runs the scene and the array waits for it.
#pragma once

#include <filesystem>
#include <string>

#include "pipeline/scene_desc.hpp"

namespace meniscus::pipeline {

struct FarmOptions {
  std::filesystem::path scene_file;  ///< as given; made absolute in the scripts
  std::filesystem::path output_dir;  ///< the run's folder; made absolute
  int first_frame = 0, last_frame = -1;  ///< -1: the scene's last
  int chunk = 24;                        ///< frames per array task
  bool simulate = false;                 ///< a first job runs the scene (meniscus run)
  std::string video_source = "preview";
};

struct FarmScripts {
  std::filesystem::path folder;  ///< out/farm/
  std::filesystem::path simulate, render, video;  ///< simulate is empty without FarmOptions::simulate
  int tasks = 0;
};

/// Writes out/farm/{simulate,render,video}.sbatch (each atomically, executable) that run this
/// executable (`exe`). InputError for a bad range or chunk.
FarmScripts write_farm_scripts(const SceneDesc& scene, const FarmOptions& options, const std::filesystem::path& exe);

/// Submits the scripts with sbatch, chained by afterok dependencies; returns the job ids as
/// "simulate render video" (no simulate id without one). InputError when sbatch is missing or fails.
std::string submit_farm(const FarmScripts& scripts);

}  // namespace meniscus::pipeline
