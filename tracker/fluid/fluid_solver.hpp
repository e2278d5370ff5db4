// The multi-phase fluid solver that drives the tracker (paper §4, first paragraph): MAC
// velocities on a sparse block grid coarser than the tracker's, BFECC self-advection, gravity
// and scene force fields, and a variable-density pressure projection whose densities come
// sharply from the tracker's material of every cell. Air is a phase with its own density
// near the liquids (so trapped air pockets and bubbles rise); air far from every liquid is
// not stored and is held at hydrostatic pressure.
#pragma once

#include <vector>

#include "tracker/cell_materials.hpp"
#include "tracker/fluid/advect_velocity.hpp"
#include "tracker/fluid/fluid_materials.hpp"
#include "tracker/fluid/mac_velocity.hpp"
#include "tracker/fluid/mic_pcg.hpp"
#include "tracker/fluid/pressure_projection.hpp"
#include "tracker/fluid/solid_fractions.hpp"
#include "tracker/fluid/surface_velocity.hpp"

namespace meniscus {
class BinaryWriter;
class BinaryReader;
}  // namespace meniscus

namespace meniscus::fluid {

/// A rotational force field (the stirring of the paper's Fig. 15): acceleration
/// strength * (axis x (x - center)), so `strength` is an angular acceleration in rad/s^2,
/// applied to every phase while start <= t < end.
struct ForceField {
  Vec3 center = Vec3::Zero();
  Vec3 axis{0, 1, 0};
  double strength = 0;
  double start = 0, end = 1e30;
};

struct FluidOptions {
  Vec3 gravity{0, -9.81, 0};
  double gravity_start = 0;  ///< gravity acts from this time on (the paper's Fig. 15 stirs without it first)
  int band_blocks = 1;  ///< blocks of 8^3 cells kept around every liquid cell
  double cfl = 1.0;     ///< largest travel per substep, in fluid cells
  /// The CFL limit counts the air's faces too. Off, only faces with a liquid on either side
  /// count: air next to a liquid a thousand times heavier takes speeds the liquid never has
  /// (thin air channels in a crumpled surface), which would set every substep, while the
  /// surfaces move with the liquids' velocity (surface_layers > 0). With surface_layers 0 the
  /// tracker samples the air, so it always counts then.
  bool cfl_air = false;
  AdvectVelocityOptions advection;
  FluidMaterialsOptions materials;
  PcgOptions pressure;
  std::vector<ForceField> forces;
  int extrapolation_layers = BlockLayout::kSize + 2;
  bool extrapolate_slivers = true;  ///< faces of cells centred in solids take their open neighbours' velocity
  /// Faces inside the containers' walls hold the tangential part of the extrapolated velocity
  /// (slip walls, see wall_slip.hpp); off, they hold 0 (closed) or the extrapolation (slivers).
  bool slip_walls = true;
  /// Layers of air faces next to the liquids that take the liquids' velocity in what the
  /// tracker samples (surface_velocity.hpp); 0: the tracker samples the solver's own field.
  int surface_layers = 3;
};

/// What the last step did, for the frame statistics and the benchmarks.
struct FluidStepStats {
  double seconds_advect = 0, seconds_forces = 0, seconds_project = 0;
  ProjectionStats projection;
  long clamped = 0;       ///< BFECC values sent back to first order
  int stored_blocks = 0, core_blocks = 0;
  int gap_cells = 0, sliver_cells = 0;  ///< see fluid_materials
  long wall_faces = 0;                  ///< faces set by the slip constraint
};

class FluidSolver {
 public:
  /// `density` per material id (index tracker::kAir = air, kFirstLiquid.. = liquids; solids
  /// are not phases). `solids` gives the containers' open face fractions.
  FluidSolver(const CellGrid& grid, std::vector<double> density, SolidFractions solids, FluidOptions options);

  /// Advances the velocity from t to t + dt with the materials the tracker reports now;
  /// `target_divergence` per material id (1/s, volume control), empty for none.
  void step(const tracker::CellMaterials& materials, double t, double dt,
            const std::vector<double>& target_divergence = {});
  /// The solver's velocity, every phase's.
  const MacVelocity& velocity() const { return vel_; }
  /// The velocity the tracker samples over the next substep: velocity(), with the air next to
  /// the liquids moving as they do (FluidOptions::surface_layers).
  const MacVelocity& tracker_velocity() const { return surface_.u[0].empty() ? vel_ : surface_; }
  MacVelocity& mutable_velocity() { return vel_; }
  const std::vector<double>& pressure() const { return pressure_; }
  /// Largest stable substep: cfl cells per step, counting the speed gravity adds within it
  /// (Bridson 2015: u_max + sqrt(cfl dx |g|)).
  double stable_dt() const { return stable_dt(max_speed()); }
  /// The same limit for another speed.
  double stable_dt(double speed) const;
  /// The speed the pipeline's CFL limit counts with these materials: max_speed over the faces
  /// with a liquid cell on either side, or over all of them with FluidOptions::cfl_air.
  double cfl_speed(const tracker::CellMaterials& materials) const;
  /// Largest |u| per axis over the faces, combined as a vector's length.
  double max_speed() const;
  const FluidStepStats& last_step() const { return stats_; }
  const CellGrid& grid() const { return grid_; }
  const std::vector<double>& density() const { return density_; }
  const SolidFractions& solids() const { return solids_; }
  const std::vector<std::uint8_t>& core_blocks() const { return core_; }
  /// Bytes of the sparse fields (velocity, pressure, block tables); the dense per-cell
  /// inputs (materials, solid fractions) are counted by memory_bytes_dense.
  size_t memory_bytes() const;
  size_t memory_bytes_dense(const tracker::CellMaterials& m) const;

  /// The state between steps, for checkpoints (fluid_state.cpp): the stored blocks, the
  /// velocity and the pressure (the next projection's warm start). The grid, densities,
  /// solids and options are the scene's; the core blocks are found anew every step.
  void save_state(BinaryWriter& out) const;
  /// Throws std::runtime_error when the saved state does not fit this solver's grid.
  void load_state(BinaryReader& in);

 private:
  void update_layout(const tracker::CellMaterials& materials);
  void apply_forces(double t, double dt);
  void invalidate_sliver_faces(std::array<std::vector<std::uint8_t>, 3>& valid) const;
  void extrapolate(const std::array<std::vector<std::uint8_t>, 3>& valid);
  double max_liquid_speed(const tracker::CellMaterials& materials) const;

  CellGrid grid_;
  std::vector<double> density_;
  SolidFractions solids_;
  FluidOptions options_;
  MacVelocity vel_;
  MacVelocity surface_;  // tracker_velocity(), made by every step (empty before the first, or when off)
  std::vector<double> pressure_;
  std::vector<std::uint8_t> core_;
  FluidStepStats stats_;
};

}  // namespace meniscus::fluid
