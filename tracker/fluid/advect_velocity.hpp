// Velocity self-advection by BFECC (paper §4: the solver advects velocity with BFECC, as the
// tracker does its RLS): forward, backward, corrected forward semi-Lagrangian steps, with a
// clamp that falls back to the first-order value where the correction leaves the range of
// its stencil (Selle et al. 2008), so no new extrema appear.
#pragma once

#include "tracker/fluid/mac_velocity.hpp"

namespace meniscus::fluid {

struct AdvectVelocityOptions {
  bool bfecc = true;  ///< false: plain semi-Lagrangian (first order)
};

/// Advects every stored face of `vel` through itself over dt. Returns how many face values
/// the clamp sent back to first order.
long advect_velocity(MacVelocity& vel, double dt, const AdvectVelocityOptions& options = {});

}  // namespace meniscus::fluid
