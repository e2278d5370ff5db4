// Checkpoints of a run (issue "Long runs"): the whole state a simulation needs to go on
// exactly, one versioned binary file per checkpointed frame in <output>/checkpoint/, written
// atomically. A checkpoint carries the scene's simulation keys, so a run resumes only from
// what the same simulation wrote; the last two matching ones are kept (or all, by scene key).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/scene_desc.hpp"
#include "pipeline/simulation.hpp"

namespace meniscus::pipeline {

struct CheckpointFile {
  std::filesystem::path path;
  int frame = 0;
  std::uint64_t hash = 0;  ///< of the simulation keys it was written with
  std::map<std::string, std::string> keys;
};

/// <output>/checkpoint
std::filesystem::path checkpoint_folder(const std::filesystem::path& output_dir);

/// Writes the simulation's state at its current frame (checkpoint_0040.bin), then prunes:
/// checkpoints of other simulation keys go (their frames are being rewritten), and of the
/// matching ones the two of the highest frames stay unless the scene keeps all. Returns the path.
std::filesystem::path write_checkpoint(const std::filesystem::path& output_dir, const SceneDesc& scene,
                                       const Simulation& simulation);

/// The readable checkpoints in the folder, ascending frame (files that are not checkpoints,
/// or are damaged, are left out).
std::vector<CheckpointFile> list_checkpoints(const std::filesystem::path& output_dir);

/// The newest checkpoint of this scene's simulation keys at or before `at_most`, if any.
std::optional<CheckpointFile> newest_checkpoint(const std::vector<CheckpointFile>& all, const SceneDesc& scene,
                                                int at_most);

/// "checkpoint_0040.bin was written with other simulation keys: /resolution, /time/fps": why
/// none of `all` matches the scene (empty when `all` is empty).
std::string mismatch_message(const std::vector<CheckpointFile>& all, const SceneDesc& scene);

/// Restores a checkpoint into a simulation built from the same scene; InputError naming the
/// file when it is damaged or does not fit.
void load_checkpoint(const CheckpointFile& file, Simulation& simulation);

}  // namespace meniscus::pipeline
