// Type-1 and type-2 remeshing (paper §6.1, Alg. 1-3, Eq. 16): inside the marked 2h cells
// (type-2: their h cells), S is replaced by marching cubes surfaces of each material built from
// the node materials; stencil points are S's crossings where they are valid and the interface
// position of Eq. 16 (with d_R where an RLS isosurface crosses) on ridging edges, ditching edges
// and edges S does not cross once. The clipped S and the new surface are stitched along the
// region boundary; a region whose stitch does not close grows.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "tracker/mesh_distance.hpp"
#include "tracker/srg.hpp"
#include "tracker/surface_mesh.hpp"
#include "tracker/voxelize.hpp"

namespace meniscus::tracker {

class TriangleBins;

struct RemeshOptions {
  /// The lattice level of the cells: the 2h mesh cells (type-1), or the h cells of type-2
  /// remeshing (Srg::kFinest; §6.1: the cells RLS isosurfaces cross, contoured at the RLS's own
  /// resolution), which grow by whole 2h cells, whose faces the flood fill keeps simple.
  int level = Srg::kMeshLevel;
  int max_growth = 6;  ///< times a region may grow because its stitch did not close
  bool fill_holes = true;     ///< last resort: triangulate holes that still do not close
  /// New stencil points stay at least this fraction of an edge away from its nodes, so no
  /// triangle collapses onto a node.
  double min_fraction = 0.02;
  /// 0: no limit. Otherwise a region that would grow beyond this many 2h cells is left as it is
  /// (the caller's guess that it is small was wrong).
  int max_cells = 0;
  /// A region whose remeshing would take more than this fraction of a material's volume in
  /// `volumes` (and more than eight 2h cells) is refused: S is left as it is there. Such regions are sheets thinner than a 2h cell pressed together, which
  /// contouring on the 2h cells would erase. 0: no limit (the default: a refused region keeps
  /// its intersections, and later passes meet them grown; scenes/nine_liquids.json uses 0.1).
  double max_volume_change = 0.0;
  /// Each material's volume of S before the pass (null: no volume limit).
  const std::map<MaterialId, double>* volumes = nullptr;
  /// Fill RemeshStats::volume_change and erased (sheet rupture's droplets).
  bool record_erased = false;
  /// d_R per level and node (RegionNodes): on an edge from a node of a region that stays in
  /// the RLS (material from kRegionSurface on) to one outside it, Eq. 16 reads d_R at both
  /// ends, so its S+ and the cavity around it lie on the region's own isosurface (null: the
  /// field's d, min(d_S, d_R) at the outer node).
  const MaterialField* region_distance = nullptr;
};

struct RemeshStats {
  int cells = 0;            ///< 2h cells remeshed (or holding the h cells remeshed), after growth
  int growth_rounds = 0;    ///< tries that grew the region
  int holes_filled = 0;     ///< last-resort hole triangulations
  int triangles_removed = 0;
  int triangles_added = 0;
  bool reverted = false;    ///< the result was not closed and manifold: S was left as it was
  std::string failure;      ///< why, when reverted
  int skipped = 0;          ///< regions left alone because they outgrew max_cells
  int refused = 0;          ///< regions left alone because of max_volume_change
  /// The 2h cells remeshed (or holding the h cells remeshed), after growth, in std::array's
  /// order; empty if S was left as it was.
  std::vector<Ijk> region;
  /// With RemeshOptions::record_erased, once spliced: each material's volume change, and the
  /// vertices of S the remeshing no longer uses, with their material.
  std::map<MaterialId, double> volume_change;
  std::vector<std::pair<MaterialId, Vec3>> erased;

  /// Sums the counts of another call (region: the union).
  RemeshStats& operator+=(const RemeshStats& o);
};

/// The cells of `level` (the h level unless told) that some 2h cells hold.
std::vector<Ijk> level_cells_of(const std::vector<Ijk>& mesh_cells, int level = Srg::kFinest);

/// Remeshes the cells `marked` (min-corner coordinates on the lattice of RemeshOptions::level) of
/// `grid`; vertices that no triangle uses any more stay in `mesh`
/// (SurfaceMesh::remove_unused_vertices drops them). `field` holds the level's nodes' materials
/// (after material estimation) and distances; `bins` are on the 2h lattice.
/// Each attempt works on the patch of S around the cells (found in `bins`, which follows the
/// splice; without it one is built), so its cost follows the region, not S.
RemeshStats remesh_cells(SurfaceMesh& mesh, const Srg& grid, const Voxelization& vox, const MaterialField& field,
                         const std::vector<Ijk>& marked, const RemeshOptions& options = {},
                         TriangleBins* bins = nullptr);

}  // namespace meniscus::tracker
