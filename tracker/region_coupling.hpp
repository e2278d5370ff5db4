// Mesh/RLS coupling inside the topology pass (paper §3.3 Eq. 3-4, §5.3 "Cell Test with RLS",
// §6.1 type-2 operation): RLS regions that touch or cross S are marked; the 2h cells their
// isosurfaces cross, and the cells inside them that S crosses, become complex; their nodes take
// (M_R, d_R) and their neighbours d = min(d_S, d_R), so the pass's type-2 remeshing contours
// them into S on the h cells (Alg. 3) with per-material marching cubes stitched to S along the
// region boundary; then they leave the RLS. Isolated regions (far from S) are left alone.
#pragma once

#include <cstdint>
#include <vector>

#include "tracker/mesh_distance.hpp"
#include "tracker/regional_level_set.hpp"
#include "tracker/voxelize.hpp"

namespace meniscus::tracker {

/// Bounding box of the nodes inside some region (empty when no node is).
Aabb region_bounds(const RegionalLevelSet& rls);

/// `levels` (background cells of the pass's `grid`, refined around S; empty: all 0) raised
/// wherever a region's node lies within one background cell: to the RLS level h where the node
/// is that near its region's isosurface and the region reaches into S's band (so it may meet S),
/// else to the mesh level.
std::vector<std::uint8_t> region_band_levels(const RegionalLevelSet& rls, const Srg& grid,
                                             std::vector<std::uint8_t> levels);

/// f's region part (r, d_R) sampled on the pass's grid, per level and node (r = 0 away from regions).
struct RegionNodes {
  std::array<std::vector<RlsValue>, Srg::kLevels> value;
};
RegionNodes sample_regions(const RegionalLevelSet& rls, const Srg& grid);

struct Coupling {
  std::vector<int> regions;  ///< codes of the regions that touch or cross S, ascending
  std::vector<Ijk> cells;    ///< the mesh-level cells to remesh for them, sorted
};

/// The cell test with RLS: a region is coupled when a 2h cell with one of its nodes at a corner
/// (or at one of its h nodes) is crossed by S (or has corners in an invalid state, or in
/// different materials of S). Its cells are those its isosurface crosses, read on the h nodes
/// (without `on_h`, on the 2h corners alone, for contouring on the 2h cells).
Coupling couple_regions(const Srg& grid, const Voxelization& vox, const RegionNodes& nodes, bool on_h = true);

/// Eq. 3-4 for the coupled regions: their nodes take m = M_R(r) and d = d_R on every level;
/// the ether nodes of the coupling's cells (2h corners and h nodes) d = min(d_S, d_R), so
/// Eq. 16 finds the isosurface. The nodes of `staying[j]` (regions that stay in the RLS) take
/// kRegionSurface + j instead, so that remeshing contours them as a surface of their own (S+).
void apply_region_materials(MaterialField& field, const RegionalLevelSet& rls, const RegionNodes& nodes,
                            const Coupling& coupling, const Srg& grid, const std::vector<int>& staying = {});

/// §6.1 S+: of the coupled regions, those that stay in the RLS, at most kMaxRegionSurfaces,
/// ascending: liquid regions of 16 h nodes or more, not wrapped, whose liquid S does not hold at the nodes of the
/// type-2 region that holds their cells (one meeting its own liquid joins it), and whose cells
/// lie in one type-2 region and in no type-1 one (`type1`: the type-1 cells), so that the pass
/// contours all of each or nothing. `field` as S gives it, before apply_region_materials.
std::vector<int> staying_regions(const RegionalLevelSet& rls, const Coupling& coupling, const RegionNodes& nodes,
                                 const MaterialField& field, const std::vector<std::vector<Ijk>>& type2,
                                 const std::vector<Ijk>& type1, const Srg& grid);

/// The regions' nodes become ether (code 0); the remaining interfaces' distances are recomputed.
void remove_regions(RegionalLevelSet& rls, const std::vector<int>& regions);

}  // namespace meniscus::tracker
