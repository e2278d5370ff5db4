// Slip walls for the velocity the tracker and the self-advection sample: the faces inside a
// container's wall hold the extrapolated fluid velocity less its component along the wall's
// normal. Zero there (or the unchanged extrapolation) would make the trilinear field near a
// curved wall a one-cell shear layer with a divergence of order |u| / dx, which the liquid
// touching the wall takes as a gain or loss of volume.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "tracker/fluid/mac_velocity.hpp"
#include "tracker/fluid/solid_fractions.hpp"

namespace meniscus::fluid {

/// Replaces every face that the projection did not set (`projected` is 0) and whose position
/// lies inside a solid with the a-component of v - (v . n) n, v the sampled velocity there
/// and n the wall's normal; such a face outside the wall but within a cell of it keeps the
/// fraction d / dx of the normal part (d its distance to the wall), so the normal velocity
/// falls to 0 at the wall: the extrapolation alone gave a floor on a face plane the velocity of
/// the cell above, which lifted a liquid off the floor where it welled up and left air under it.
/// Faces on the domain's own walls are left as they are (closed), but for an open top.
/// Returns the number of faces set.
long constrain_to_walls(MacVelocity& vel, const SolidFractions& solids,
                        const std::array<std::vector<std::uint8_t>, 3>& projected);

}  // namespace meniscus::fluid
