// Variable-density pressure projection, div((1/rho) grad p) = div(u*)/dt (paper §4), on the
// sparse MAC grid. Face densities are sharp: across an interface the density is the blend of
// the two sides by where the interface crosses the segment between the cell centres (the
// ghost-fluid treatment of a density jump with continuous pressure, Liu et al. 2000), so the
// interface position enters to second order. Solids enter through open face fractions (Batty
// et al. 2007). Stored but non-core cells are far air held at hydrostatic air pressure.
#pragma once

#include <vector>

#include "tracker/fluid/mac_velocity.hpp"
#include "tracker/fluid/mic_pcg.hpp"
#include "tracker/fluid/solid_fractions.hpp"

namespace meniscus::fluid {

struct ProjectionInput {
  const tracker::CellMaterials* materials = nullptr;
  const std::vector<double>* density = nullptr;  ///< per material id (kg/m^3)
  const SolidFractions* solids = nullptr;
  const std::vector<std::uint8_t>* core = nullptr;  ///< per block: cells solved for
  Vec3 gravity = Vec3::Zero();  ///< for the hydrostatic pressure of the far air
  /// Per material id, the divergence (1/s) the projection leaves in that material's cells
  /// (volume control); none: zero everywhere.
  const std::vector<double>* target_divergence = nullptr;
};

struct ProjectionStats {
  int unknowns = 0;
  PcgResult solve;
  double divergence_before = 0;  ///< max |div u| over solved cells, 1/s
  double divergence_after = 0;
  double seconds_build = 0, seconds_solve = 0, seconds_update = 0;
};

/// Makes `vel` divergence-free over the solved cells. `pressure` (cells, laid out like the
/// velocity) is the warm start and receives the solution. Faces with no open area get 0;
/// faces between two unsolved cells are left for extrapolation, and `valid` (per face value,
/// per axis) says which faces now hold a projected velocity.
ProjectionStats project(MacVelocity& vel, std::vector<double>& pressure, const ProjectionInput& in, double dt,
                        const PcgOptions& options, std::array<std::vector<std::uint8_t>, 3>* valid = nullptr);

/// Largest |div u| (1/s) over the cells `project` would solve for, with open fractions.
double max_divergence(const MacVelocity& vel, const ProjectionInput& in);

}  // namespace meniscus::fluid
