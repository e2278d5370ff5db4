// Volume restoration after a topology pass (our addition; Mueller 2009's global volume
// correction, on free surfaces only): remeshing on the 2h cells erases what is thinner than a
// cell, and where a stirred liquid has been drawn out into sheets and tendrils a pass can take a
// tenth of it or more. Each liquid gets that volume back at once by moving its free surface
// (the vertices on no contact with another liquid) along the normals by one distance, as a
// broken sheet's liquid retracts into the rest, instead of waiting for the solver's volume
// control while the next passes take more.
#pragma once

#include <functional>
#include <map>

#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

/// Moves each material's free vertices of S along their area-weighted normals so that its
/// enclosed volume becomes `target`'s, by at most `max_offset` (materials without a target or
/// without free surface are left alone). With `solid_distance` (negative inside the
/// containers' walls), vertices within `max_offset` of a wall are not free: the tracker does
/// not see walls, and would push the liquid into them. Returns the distance each material moved.
std::map<MaterialId, double> restore_volumes(SurfaceMesh& mesh, const std::map<MaterialId, double>& target,
                                             double max_offset,
                                             const std::function<double(const Vec3&)>& solid_distance = {});

}  // namespace meniscus::tracker
