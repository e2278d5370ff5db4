// Material estimation for ambiguous nodes (paper §5.2, Eq. 11): a node whose voxelized state is
// invalid takes M_R of the RLS region at its back-traced position, or else the material
// interpolated there from the previous pass's (m, d_S) field with the order-independent
// combination of Eq. 12-15.
#pragma once

#include <functional>

#include "tracker/mesh_distance.hpp"
#include "tracker/regional_level_set.hpp"

namespace meniscus::tracker {

struct PreviousMaterials {
  const Srg* grid = nullptr;          ///< G_old; null on the first pass
  const MaterialField* field = nullptr;
};

/// Fills every node of `field` whose material is -1 (keeping its d). `back_trace` maps a node position to
/// where its material came from over the topology period. Nodes the previous field cannot
/// decide (no previous pass, or only undecided neighbours there) take the voxelized state's
/// material (the smallest member of the queue). Returns how many nodes were decided.
int estimate_materials(MaterialField& field, const Srg& grid, const Voxelization& vox,
                       const std::function<Vec3(const Vec3&)>& back_trace, const PreviousMaterials& previous,
                       const RegionalLevelSet* rls);

}  // namespace meniscus::tracker
