// Sheet rupture (our addition to §7, after the paper's particle generation for ruptured films):
// a sheet of liquid stretched thinner than a fraction of a cell is below what the grid and the
// solver can see, and stirring thins it without limit (its area, and the mesh, grow
// exponentially). Such sheets break: the topology pass remeshes their cells, which erases
// them, and the liquid they held becomes droplets at the vertices the remeshing removed. The
// same droplets keep what any pass's remeshing erases past a limit (TopologyOptions::shed_erased).
#pragma once

#include <map>
#include <vector>

#include "tracker/marked_cells.hpp"
#include "tracker/mesh_quality.hpp"
#include "tracker/remesh.hpp"
#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

/// The cells of `lattice` that hold the centroid of a triangle behind which its material is
/// thinner than `thickness`: the ray from the centroid against the triangle's normal leaves
/// the material, through a triangle of the same material facing the other way, within that
/// distance. Sorted.
std::vector<Ijk> thin_sheet_cells(const SurfaceMesh& mesh, const MarkedCells& lattice, double thickness);

/// The droplets of a remeshing that erased sheets (RemeshOptions::record_erased): each material
/// that lost volume sheds one piece per cell of `lattice` holding vertices it lost, the loss
/// shared by their count.
std::vector<RemovedPiece> rupture_droplets(const RemeshStats& erased, const MarkedCells& lattice);

/// The droplets of what a pass's remeshing erased (RemeshOptions::record_erased, summed over
/// the cells `remeshed`): a liquid that lost more than `limit` of its volume in `volumes` sheds
/// the loss, less what S counted twice (the 2h nodes inside it twice that reach those cells,
/// whose merging is no loss), in the share of its lost vertices away from such nodes. Smaller
/// losses are contouring's rounding and shed nothing (TopologyOptions::shed_erased).
std::vector<RemovedPiece> erased_droplets(const RemeshStats& erased, const std::vector<Ijk>& remeshed, const Srg& grid,
                                          const Voxelization& vox, const std::map<MaterialId, double>& volumes,
                                          double limit);

}  // namespace meniscus::tracker
