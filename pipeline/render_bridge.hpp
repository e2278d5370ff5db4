// FrameSurfaces (tracker) + solids + scene materials -> RenderScene (renderers), so that
// render/ never sees a tracker type.
#pragma once

#include "pipeline/initial_surfaces.hpp"
#include "pipeline/scene_desc.hpp"
#include "render/render_scene.hpp"
#include "tracker/surface_tracker.hpp"

namespace meniscus::pipeline {

render::RenderScene to_render_scene(const SceneDesc& scene, const tracker::FrameSurfaces& frame,
                                    const std::vector<SolidMesh>& solids);

/// Scene material index of a tracker liquid or air id.
int scene_material_of(const SceneDesc& scene, tracker::MaterialId id);

}  // namespace meniscus::pipeline
