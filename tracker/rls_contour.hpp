// Explicit faces from RLS isosurfaces (paper §6.1 "Appending Contoured Mesh", S+): multi-material
// marching cubes over the h-level cells of the SRG, one closed mesh per RLS region.
#pragma once

#include <vector>

#include "tracker/regional_level_set.hpp"
#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

struct RegionMesh {
  int code = 0;
  MaterialMesh mesh;  ///< labelled with the region's material M_R(k)
};

/// The boundary of every region k > 0 as a closed, outward-oriented mesh (regions must stay
/// inside the refined band and away from the domain walls). Ascending code.
std::vector<RegionMesh> contour_regions(const RegionalLevelSet& rls);

}  // namespace meniscus::tracker
