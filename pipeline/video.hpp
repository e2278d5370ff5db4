// `meniscus video`: a run's frames as an H.264 mp4, assembled by Debian's ffmpeg.
#pragma once

#include <filesystem>
#include <string>

#include "pipeline/scene_desc.hpp"

namespace meniscus::pipeline {

struct VideoOptions {
  std::string source = "preview";  ///< preview, render or turntable: the folder of PNG frames
  double fps = 0;                  ///< 0: the scene's (turntables: 24)
};

/// Writes out/<source>.mp4 (H.264, yuv420p, odd sizes padded by a pixel) from
/// out/<source>/frame_NNNN.png, which must run without gaps from the first one found; written
/// under a temporary name and renamed. InputError when ffmpeg is missing, when there are no
/// frames or a gap, and when ffmpeg fails (its own message goes to stderr).
std::filesystem::path make_video(const SceneDesc& scene, const std::filesystem::path& out, const VideoOptions& options);

}  // namespace meniscus::pipeline
