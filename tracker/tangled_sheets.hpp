// Tangled interior sheets (paper §3.2): thin layers of liquids pressed into each other, which
// contouring on the 2h cells cannot separate and erases. A seed vertex lies near the medial
// axis of its liquid, and the two opposite rays along its normal cross three or more
// interfaces within reach, through triangles of at least two materials. Sheets spread from the
// seeds over one-rings to the vertices near the medial axis. The topology pass looks for them in
// its marked regions (§3.2 away from air only, as meshes keep free surfaces sharp; by default
// also near air) and contours those regions on the h cells, the RLS resolution, instead of the
// 2h cells.
#pragma once

#include <vector>

#include "tracker/marked_cells.hpp"
#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

struct TangledSheetOptions {
  double reach = 4.0;       ///< the rays' length, in h
  int crossings = 3;        ///< interfaces the two rays cross within reach (coincident twins: one)
  double medial = 2.0;      ///< seeds and spreading: vertices within this many h of the medial axis
  int max_vertices = 3000;  ///< per sheet
  /// Where air is within reach too (our extension: the sheets that stirring stretches in air);
  /// false: the paper's interior sheets only (the topology pass reads it).
  bool near_air = true;
};

/// Each tangled sheet's vertices, ascending; sheets in the order of their lowest seed. With
/// `among` (a flag per vertex), only flagged vertices are seeds or join a sheet.
std::vector<std::vector<int>> tangled_sheets(const SurfaceMesh& mesh, double h, const TangledSheetOptions& options,
                                             const std::vector<char>* among = nullptr);

/// The cells of `lattice` that hold a vertex of the sheets, sorted.
std::vector<Ijk> sheet_cells(const SurfaceMesh& mesh, const std::vector<std::vector<int>>& sheets,
                             const MarkedCells& lattice);

}  // namespace meniscus::tracker
