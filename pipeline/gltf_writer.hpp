// glTF 2.0 binary (.glb) of a frame's meshes: one named node per mesh with POSITION, NORMAL
// and _VELOCITY, materials with KHR_materials_ior / transmission / volume from the scene's
// `ior` and `attenuation_*`, and the scene's camera. glTF is y-up: the meshes must be too.
#pragma once

#include <cstdint>
#include <vector>

#include "pipeline/export_mesh.hpp"
#include "pipeline/scene_desc.hpp"

namespace meniscus::pipeline {

/// Each mesh's `material` indexes `materials` (the scene's, or with the interfaces' appended).
std::vector<std::uint8_t> encode_glb(const SceneDesc& scene, const std::vector<ExportMesh>& meshes,
                                     const std::vector<MaterialDesc>& materials);
inline std::vector<std::uint8_t> encode_glb(const SceneDesc& scene, const std::vector<ExportMesh>& meshes) {
  return encode_glb(scene, meshes, scene.materials);
}

}  // namespace meniscus::pipeline
