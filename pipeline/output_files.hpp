// The output folder of a run and atomic file writes (temp name in the same folder, then
// rename), so a reader never sees a half-written frame and a failed write loses nothing.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace meniscus::pipeline {

/// Writes bytes to `path` atomically; throws std::runtime_error naming the path on failure.
void write_file_atomic(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes);
void write_file_atomic(const std::filesystem::path& path, const std::string& text);

/// Creates `dir` (and parents) and proves it writable; throws InputError
/// "<dir>: cannot write output folder: <reason>" otherwise. Returns `dir` (for initialisers).
std::filesystem::path prepare_output_folder(const std::filesystem::path& dir);

/// Removes the temporary files (name.tmp.PID.N) that a killed run left under `dir`, in it and
/// its sub-folders, whose process is gone (a live writer's stay). Returns how many went.
int remove_stale_temp_files(const std::filesystem::path& dir);

/// "frame_0007.png"-style name: prefix, frame zero-padded to 4 digits, extension.
std::string frame_file_name(const std::string& prefix, int frame, const std::string& ext);

}  // namespace meniscus::pipeline
