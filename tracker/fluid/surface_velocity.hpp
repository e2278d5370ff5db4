// The velocity the tracker's surfaces sample. Air is a phase of the solver, a thousand times
// lighter than the liquids, so it slips past them fast (stirred, jetting through a neck) while
// they barely move; the trilinear stencil of a vertex on a liquid's free surface blends in
// faces that lie wholly in that air, and the tangential jump between the phases shears the
// surface at the scale of a cell, the grid-scale Kelvin-Helmholtz growth that crumples free
// surfaces without limit. Those faces take the liquids' velocity extrapolated from the faces
// next to liquid instead, as free-surface solvers move their surfaces with the liquid's.
#pragma once

#include "tracker/cell_materials.hpp"
#include "tracker/fluid/mac_velocity.hpp"
#include "tracker/fluid/solid_fractions.hpp"

namespace meniscus::fluid {

/// `vel`, with every open face between two air cells within `layers` faces of a face that
/// touches a liquid cell replaced by the extrapolated liquid velocity (farther air, and faces
/// at walls, keep theirs).
MacVelocity surface_velocity(const MacVelocity& vel, const tracker::CellMaterials& materials,
                             const SolidFractions& solids, int layers);

}  // namespace meniscus::fluid
