// The node sample f = (m, r, d) of paper Eq. 3-4 for the mesh part: at every SRG node the
// material m from voxelization and d_S, the distance to the surface of that material's mesh
// (for air nodes, to the nearest mesh), exact within a band around S. Also the SRG refinement
// around S itself.
#pragma once

#include <array>
#include <vector>

#include "tracker/regional_level_set.hpp"
#include "tracker/srg.hpp"
#include "tracker/surface_mesh.hpp"
#include "tracker/voxelize.hpp"

namespace meniscus::tracker {

/// Background-cell levels for a band of `band_h` h around every triangle of S: level 1 (the
/// 2h mesh level) in the band, merged with `levels` (e.g. the RLS band) by taking the maximum.
std::vector<std::uint8_t> mesh_band_levels(const SurfaceMesh& mesh, const Srg& grid, double band_h,
                                           std::vector<std::uint8_t> levels);

/// (m, d_S) per node and level. Nodes in valid states take their material (air when empty);
/// invalid nodes keep material -1 until material estimation decides (§5.2), with d the distance
/// to the nearest mesh of any material. d_S is exact
/// within `radius` and `radius` beyond it.
using MaterialField = RegionalLevelSet::LevelValues;
/// Without `distances`, every d is `radius` (the cap) until fill_distances makes it exact.
MaterialField material_field(const SurfaceMesh& mesh, const Srg& grid, const Voxelization& vox, double radius,
                             bool distances = true);

/// Exact d_S (within `radius`) at the given nodes of `level` (the 2h mesh level unless told), to the mesh of each
/// node's material in `field` (the nearest mesh for air, undecided nodes and materials `mesh`
/// no longer has): for the nodes where a topology pass needs it, since computing d_S
/// everywhere would cost more than the rest of the pass.
void fill_distances(MaterialField& field, const SurfaceView& mesh, const Srg& grid, const std::vector<int>& nodes,
                    double radius, int level = Srg::kMeshLevel);

}  // namespace meniscus::tracker
