// Cell test without RLS (paper §5.3): on the 2h cells of the SRG, ridging edges (an invalid
// end node, or surfaces of two materials overlapping along the edge) make their cells
// complex; ditching edges (a gap between two materials, as at a contact) do not. A flood fill
// then grows the marked cells until every face bounding a region is topologically simple: no
// ridging edge and no edge crossed twice by one material.
#pragma once

#include <vector>

#include "tracker/srg.hpp"
#include "tracker/surface_mesh.hpp"
#include "tracker/voxelize.hpp"

namespace meniscus::tracker {

struct EdgeClass {
  bool ridging = false;
  bool ditching = false;
  bool multi_crossed = false;  ///< crossed more than once by one material's surface
};

/// Classifies the edge from node `node` of a refined level (the 2h mesh level unless told) to
/// its +axis neighbour `next`.
EdgeClass classify_edge(const Voxelization& vox, int node, int next, int axis, int level = Srg::kMeshLevel);

struct CellTestResult {
  std::vector<Ijk> complex_cells;         ///< level-1 cells (min corner) marked by ridging edges
  std::vector<std::vector<Ijk>> regions;  ///< after the flood fill: connected marked cells
  int ridging_edges = 0;
  int ditching_edges = 0;
  int multi_crossed_edges = 0;
  int blocked_by_band = 0;  ///< times the fill needed a cell outside the refined band
  int cells_tested = 0;
};

/// Marks the cells incident to ridging edges, then floods.
CellTestResult cell_test(const Srg& grid, const Voxelization& vox);

/// Cells that a material's surface passes through as a sub-cell neck: the cell holds triangles
/// of a component that reaches beyond the cell's neighbours, yet none of its nodes is inside
/// that material and none of its edges is crossed by it. Voxelization cannot see such a
/// feature, so without marking it a neck stretched thinner than 2h would never pinch off
/// (our addition to §5.3; closed droplets smaller than a cell are left alone). The rim of a
/// sheet thinner than a cell looks the same; the caller tells them apart by how far the flood
/// fill from them spreads (through a sheet, far).
std::vector<Ijk> thin_neck_cells(const SurfaceMesh& mesh, const Srg& grid, const Voxelization& vox);

/// 6-connected components of a set of cells, each sorted, in the order of their first cell.
std::vector<std::vector<Ijk>> connected_regions(const std::vector<Ijk>& cells);

/// The flood fill alone: grows a set of level-1 cells until every face between a marked and an
/// unmarked cell is topologically simple (or the band ends). Sorted.
std::vector<Ijk> grow_to_simple_faces(const Srg& grid, const Voxelization& vox, const std::vector<Ijk>& cells);

}  // namespace meniscus::tracker
