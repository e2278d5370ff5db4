// A whole run in one image: contact_sheet.png, every k-th frame of the run's preview (or path
// traced) images in a grid, each labelled with its frame number and time, for reviewers and CI.
#pragma once

#include <filesystem>

#include "pipeline/scene_desc.hpp"

namespace meniscus::pipeline {

/// Writes `out`/contact_sheet.png from out/preview/frame_NNNN.png (else out/render/) of frames
/// first..last: at most 24 tiles, 240 pixels wide, every k-th frame so that they fit. Returns its
/// path; throws InputError when no frame image of the range exists.
std::filesystem::path write_contact_sheet(const std::filesystem::path& out, const SceneDesc& scene, int first, int last);

}  // namespace meniscus::pipeline
