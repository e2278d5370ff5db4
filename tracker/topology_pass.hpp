// One topology pass of the explicit surface (paper §5 and §6.1, Alg. 1): voxelize S on an SRG
// refined around it (to h around RLS regions), estimate the materials of invalid nodes (Eq. 11),
// run the cell test with its flood fill and with RLS, and remesh the marked regions: type-2 on
// the h cells where they contour coupled regions, type-1 on the 2h cells elsewhere.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tracker/cell_test.hpp"
#include "tracker/mesh_quality.hpp"
#include "tracker/mesh_distance.hpp"
#include "tracker/remesh.hpp"
#include "tracker/tangled_sheets.hpp"

namespace meniscus::tracker {

struct TopologyOptions {
  double band = 6.0;     ///< refined band around S for voxelization and the flood fill, in h
  bool split_thin_necks = true;  ///< remesh necks thinner than a cell (they pinch off)
  /// A neck's region (after the flood fill and any growth) may hold at most this many cells
  /// per thin cell; larger ones are the rims of thin sheets and are left alone.
  double neck_region_limit = 6.0;
  /// Sheets thinner than this (in h; 0: never) rupture (tracker/sheet_rupture): their cells are
  /// remeshed, which erases them, and their liquid becomes droplets.
  double rupture_thickness = 0.0;
  /// What one pass's remeshing erases of a liquid, when it is more than this fraction of its
  /// volume (0: never), becomes droplets at the vertices it lost, one per 2h cell, so that a
  /// flooded sheet becomes spray instead of vanishing (paper §7: pieces too thin to mesh go to
  /// particles), while the small losses of contouring on the 2h cells stay as they were. So no
  /// pass takes more than this fraction of any liquid.
  double shed_erased = 0.001;
  /// Mark the cells where two materials' surfaces cross between the 2h nodes
  /// (tracker/crossing_materials), which the cell test alone leaves.
  bool mark_crossings = true;
  /// Contour RLS regions that meet S on the h cells (type-2, §6.1); false: their cells found on
  /// the 2h corners and contoured on the 2h cells with the type-1 cells, as the tracker did
  /// before type-2 remeshing (for comparisons; the pass's grid still has h cells near regions).
  bool type2_on_h = true;
  /// Contour the marked cells of tangled interior sheets (tracker/tangled_sheets, §3.2) on the
  /// h cells, where the 2h cells would erase layers thinner than a cell; false: on the 2h cells.
  bool tangled_on_h = true;
  TangledSheetOptions tangled;
  /// §6.1 S+: a liquid region that meets S stays in the RLS (with type2_on_h; not one that
  /// meets its own liquid, which joins it, nor a wrapped one): the liquids around it are
  /// contoured to its isosurface, so S holds its cavity, and its own contour comes out of the
  /// pass as S+ (materials from kRegionSurface on, TopologyMemory::region_surfaces). False: it
  /// is contoured into S and leaves the RLS, as before S+ existed.
  bool keep_regions = true;
  RemeshOptions remesh;
};

struct TopologyStats {
  double voxelize_seconds = 0, distance_seconds = 0, estimate_seconds = 0, cell_test_seconds = 0, remesh_seconds = 0;
  /// Linear in S, outside the remeshing itself: binning S's triangles for the patches, and
  /// dropping the vertices remeshing left unused.
  double bookkeeping_seconds = 0;
  int cells_tested = 0;    ///< 2h cells in the band
  int complex_cells = 0;   ///< marked by ridging edges, before the flood fill
  int thin_necks = 0;      ///< thin cells of the sub-cell necks remeshed
  int regions = 0;
  int invalid_nodes = 0;   ///< self- or intra-intersecting nodes (material estimated)
  /// The invalid nodes of the 2h mesh level by kind: inside two or more materials (overlap),
  /// inside one material twice or inside-out (self-intersection).
  int overlap_nodes = 0, self_intersecting_nodes = 0;
  int ridging_edges = 0, ditching_edges = 0;
  int coupled_regions = 0;   ///< RLS regions that touched or crossed S (§5.3)
  int absorbed_regions = 0;  ///< of those, contoured into S and removed from the RLS (§6.1)
  int coupled_cells = 0;     ///< 2h cells marked for them (their isosurfaces cross them)
  /// 2h cells whose h cells type-2 remeshing contoured (§6.1; the rest of cells_remeshed is
  /// type-1 on the 2h cells)
  int type2_cells = 0;
  int crossing_cells = 0;    ///< 2h cells marked where two materials' surfaces cross (mark_crossings)
  int ruptured_sheets = 0;   ///< regions of thin sheets remeshed (TopologyOptions::rupture_thickness)
  int thin_sheet_cells = 0;  ///< 2h cells holding thin sheets, before the flood fill
  double ruptured_volume = 0;  ///< liquid the ruptures took out of S (their droplets hold it)
  double shed_volume = 0;      ///< liquid past TopologyOptions::shed_erased that became droplets
  int tangled_vertices = 0;    ///< vertices of tangled interior sheets (TopologyOptions::tangled_on_h)
  int tangled_cells = 0;       ///< 2h cells holding them
  /// 2h cells of tangled sheets' marked regions contoured on their h cells (part of type2_cells)
  int tangled_type2_cells = 0;
  int tangled_fallbacks = 0;  ///< of their regions, reverted on the h cells and remeshed on the 2h cells
  int staying_regions = 0;    ///< coupled regions contoured as S+ that stay in the RLS (keep_regions)
  RemeshStats remesh;
  double fraction_remeshed() const { return cells_tested ? double(remesh.cells) / cells_tested : 0.0; }
  /// Sums the figures of another pass (the tracker reports the passes of a frame together).
  TopologyStats& operator+=(const TopologyStats& o);
  /// The figures as key/value pairs, in the order of stats.jsonl's "topology" object.
  std::vector<std::pair<std::string, double>> fields() const;
};

/// S as the last pass left it, kept without a copy of S: until S changes it is S itself, and
/// whatever changes S first keeps what it replaces (SurfaceTracker does: advection keeps the
/// old positions, the quality pass the old triangles).
struct KeptSurface {
  std::vector<Vec3> positions;      ///< the pass's positions, if has_positions
  std::vector<Triangle> triangles;  ///< the pass's triangles, if has_triangles
  bool has_positions = false, has_triangles = false;
  /// The pass's S: what was kept, the rest from `now`.
  SurfaceView view(const SurfaceMesh& now) const;
  /// Keeps what is not kept yet of a mesh that S is about to replace.
  void keep(SurfaceMesh&& replaced);
  /// After a pass: S itself again (the position buffer stays for advection to reuse).
  void forget();
};

/// What a pass keeps for the next one's material estimation: G_old, its field, and S as the
/// pass left it (d_S of the old field is exact only where a later estimation asked for it).
struct TopologyMemory {
  std::unique_ptr<Srg> grid;
  MaterialField field;
  KeptSurface surface;
  std::vector<int> coupled_regions;  ///< the regions the last pass coupled to S (§5.3), ascending
  /// The regions whose S+ the last pass put into S: region_surfaces[j] as material kRegionSurface + j.
  std::vector<int> region_surfaces;
};

/// Runs one pass on S with finest spacing h (the mesh level is 2h). `back_trace` maps a node
/// position to where its material was at the previous pass (identity if empty).
/// With `rls`, its regions' material decides where a back-traced node lies inside one (Eq. 11),
/// and regions that touch or cross S either stay in it, contoured as S+ (keep_regions), or are
/// contoured into S and removed from it (tracker/region_coupling). With `droplets`, the liquid of ruptured sheets is appended
/// there as pieces (without, sheets do not rupture).
TopologyStats resolve_topology(SurfaceMesh& mesh, double h, const TopologyOptions& options,
                               const std::function<Vec3(const Vec3&)>& back_trace, TopologyMemory& memory,
                               RegionalLevelSet* rls = nullptr, std::vector<RemovedPiece>* droplets = nullptr);

}  // namespace meniscus::tracker
