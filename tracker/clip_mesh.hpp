// Subdivision of S along the boundary of the marked cells, and removal of what lies inside
// them (paper §6.1, Alg. 1 lines 2 and 12, after the subdivision stitching of [32]): every
// triangle that reaches into a marked cell is cut by the lattice planes it crosses, so no
// piece crosses a cell face; pieces inside marked cells are dropped. What is left of S has its
// open boundary on the faces between marked and unmarked cells.
#pragma once

#include "tracker/marked_cells.hpp"
#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

struct ClipResult {
  SurfaceMesh mesh;          ///< S outside the marked cells; vertex ids of S are kept
  int triangles_cut = 0;     ///< triangles of S that reached into a marked cell
  int triangles_removed = 0; ///< pieces dropped inside marked cells
  /// Triangles of `mesh` made by the cut: the kept pieces and the fanned neighbours. Every
  /// edge of S's open boundary is an edge of one of them.
  std::vector<int> cut;
  /// `cut` and the whole triangles that share a vertex with a cut triangle of S: every triangle
  /// across an edge from one in `cut` is among them. Sorted.
  std::vector<int> near;
};

/// Vertices closer than `snap` (in cell units) to a lattice plane are moved onto it first,
/// which keeps the cut from making slivers.
ClipResult clip_out_cells(const SurfaceMesh& s, const MarkedCells& cells, double snap = 1e-3);

}  // namespace meniscus::tracker
