// RLS -> mesh (paper §7): after region rearrangement, a region whose isosurface area has grown
// past a threshold (condition 1), or whose wrapping material is a gas or a solid (condition 2),
// is contoured and joins S; where a liquid wraps it, that liquid gets the coincident cavity copy.
#pragma once

#include <functional>
#include <map>
#include <span>
#include <vector>

#include "tracker/mesh_to_rls.hpp"
#include "tracker/regional_level_set.hpp"
#include "tracker/rls_contour.hpp"

namespace meniscus::tracker {

/// The wrapping material of a region (§6.2): of what lies just outside its contour, the
/// material with the largest contact area. `ether_material(x)` says what fills the ether at x.
/// With `liquid_only`, the liquid other than the region's own with the largest contact (kAir
/// when none touches it): the film that the wrapping mode keeps around a bubble.
MaterialId wrapping_material(const MaterialMesh& contour, double h,
                             const std::function<MaterialId(const Vec3&)>& ether_material, bool liquid_only = false);

/// Converts the regions §7 gives back to S (and those within options.near h of S, attached
/// ones aside); returns their codes, ascending. `contours` are the regions' contours
/// (contour_regions(rls)); an attached region (RegionInfo::attached) joins S with its S+ from
/// `surfaces` (by code; else its contour), coincident with the cavity S holds for it.
std::vector<int> regions_to_mesh(RegionalLevelSet& rls, std::span<const RegionMesh> contours,
                                 const std::map<int, MaterialMesh>& surfaces, SurfaceMesh& mesh,
                                 double h, const InterconversionOptions& options,
                                 const std::function<MaterialId(const Vec3&)>& ether_material);

}  // namespace meniscus::tracker
