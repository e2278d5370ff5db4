// The phases the fluid solver sees, from the tracker's material of every cell: the density
// field must not hold pockets of air that the grid cannot carry, since an air cell inside a
// liquid is 1000 times lighter than its surroundings and the projection flings it about.
// Short runs of air between liquid and liquid (gaps between two meshes, pockets in folds the
// topology pass has not yet resolved) or between liquid and a wall (beside it, or a film
// under a liquid resting on a container; +y is up) become the liquid; cells whose centre lies inside a solid take the
// phase of their most open neighbour outside it.
#pragma once

#include "tracker/cell_materials.hpp"
#include "tracker/fluid/solid_fractions.hpp"

namespace meniscus::fluid {

struct FluidMaterialsOptions {
  int max_gap_cells = 2;  ///< longest run of air cells (along a grid line) that is filled
};

struct FluidMaterials {
  tracker::CellMaterials cells;
  int gap_cells = 0;     ///< air cells filled with liquid
  int sliver_cells = 0;  ///< cells inside solids given a neighbour's phase
};

FluidMaterials fluid_materials(const tracker::CellMaterials& in, const SolidFractions& solids,
                               const FluidMaterialsOptions& options = {});

}  // namespace meniscus::fluid
