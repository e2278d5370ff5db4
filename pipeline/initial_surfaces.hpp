// Scene bodies -> the initial multi-material surface S and the static solid meshes.
// Later bodies carve earlier ones: exactly where a body lies wholly inside another (the outer
// material gains the inner body's surface, reversed, as an inner shell); partial overlaps are
// reported and left for the tracker's topology pass.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pipeline/scene_desc.hpp"
#include "tracker/regional_level_set.hpp"
#include "tracker/surface_mesh.hpp"

namespace meniscus::pipeline {

struct SolidMesh {
  int material = 0;  ///< index into SceneDesc::materials
  tracker::MaterialMesh mesh;
  BodyShape shape = BodyShape::mesh;  ///< the body it came from
};

struct InitialSurfaces {
  tracker::SurfaceMesh liquids;  ///< closed per-material meshes of every liquid, for the tracker
  /// RLS regions of the bodies with "representation": "rls" (none: empty). As in the paper,
  /// an RLS region inside a mesh liquid does not carve it: M_R decides inside the region.
  std::optional<tracker::RegionalLevelSet> rls;
  std::vector<SolidMesh> solids; ///< static containers and obstacles
  /// Bodies with a start time (BodyDesc::start > 0), in scene order: each one's closed mesh,
  /// uncarved, joins S (or the RLS) at its frame.
  struct Later {
    int frame = 1;  ///< BodyDesc::start_frame
    tracker::SurfaceMesh mesh;
    bool rls = false;  ///< it joins as an RLS region ("representation": "rls")
  };
  std::vector<Later> later;
  std::vector<std::string> warnings;  ///< one line each, located by JSON pointer
};

/// Builds the bodies' meshes; mesh files that are missing, unreadable, open or outside the
/// domain are reported together as one InputError.
InitialSurfaces build_initial_surfaces(const SceneDesc& scene);

}  // namespace meniscus::pipeline
