// Crossings between the surfaces of two materials that the 2h cell test cannot see (our
// addition to §5.3): where two liquids' meshes pass through each other in a lens thinner than
// a cell, between the lattice's nodes and edges, no node is in two materials and no edge is
// crossed out of order, so the lens would stay. A triangle pair of different materials that
// crosses marks the cell where it crosses; remeshing the cell makes the contact anew.
#pragma once

#include <vector>

#include "tracker/marked_cells.hpp"
#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

/// The cells of `lattice` (sorted, each once) that hold a point where an edge of a triangle of
/// one material pierces a triangle of another. Pairs that share a vertex position (contact
/// twins and their neighbours, the triple lines) and pairs that only touch are not crossings.
std::vector<Ijk> crossing_material_cells(const SurfaceMesh& mesh, const MarkedCells& lattice);

}  // namespace meniscus::tracker
