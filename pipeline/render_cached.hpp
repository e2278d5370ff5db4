// `meniscus render`: a run's images drawn again from the meshes it left in mesh/, with the
// scene's current camera, materials and render settings, without simulating (a new camera
// angle or IOR, or a render farm's chunk of frames).
#pragma once

#include "pipeline/run_scene.hpp"

namespace meniscus::pipeline {

/// Draws the preview, path-traced and turntable frames of options' range from
/// out/mesh/<liquid>_NNNN.ply (turned back from the up axis mesh/scene.json names) and the
/// scene's solids. Meshes and stats.jsonl are left as they are. InputError names the first
/// frame of the range with no mesh file, and a mesh file that cannot be read.
RunResult render_from_cache(const SceneDesc& scene, const RunOptions& options);

}  // namespace meniscus::pipeline
