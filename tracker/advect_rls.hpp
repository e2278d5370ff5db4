// Advection of the regional level set on the SRG (paper §4 Eq. 6, 7, 9 and §5.2): first-order
// semi-Lagrangian with trilinear or cubic interpolation, and BFECC. The new grid G_new is the
// band around the advected interfaces; BFECC's first two steps run on G_old, the last one
// fills G_new from G_old, as Eq. 9 orders them.
#pragma once

#include "tracker/regional_level_set.hpp"
#include "tracker/velocity_field.hpp"

namespace meniscus::tracker {

enum class RlsScheme {
  sl_linear,  ///< Eq. 7 with trilinear weights combined by Eq. 12-15
  sl_cubic,   ///< Eq. 7 with tricubic interpolation; trilinear where it would leave the stencil's range
  bfecc,      ///< Eq. 9 in the h band (clamped to the stencil's range), Eq. 7 elsewhere
};

struct AdvectRlsOptions {
  RlsScheme scheme = RlsScheme::bfecc;
};

/// Moves the RLS by u from t to t + dt. Back-traces use RK3 along the flow (the paper's
/// x - U dt, at third order in time).
void advect_rls(RegionalLevelSet& rls, const VelocityField& u, double t, double dt,
                const AdvectRlsOptions& options = {});

/// phi at x with tricubic (4-point Lagrange) interpolation of the two-phase view towards the
/// trilinear result's code; falls back to trilinear where the stencil is incomplete or the
/// result is negative or a new extremum (§5.2).
RlsValue sample_cubic(const Srg& grid, const RegionalLevelSet::LevelValues& values, const Vec3& x);

}  // namespace meniscus::tracker
