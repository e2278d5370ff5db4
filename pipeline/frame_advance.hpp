// What advancing one frame cost and did (pipeline/velocity_source.*, paper §4): its substeps,
// seconds per stage, and the fluid solver's figures over those substeps.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace meniscus::pipeline {

/// The fluid solver over one frame's substeps: sums, worst cases, and the state at its end.
struct FluidFrameStats {
  long pressure_iterations = 0;        ///< PCG iterations, summed over the substeps
  double worst_relative_residual = 0;  ///< of the PCG solves
  double worst_divergence = 0;         ///< max |div u| after projection, 1/s
  long bfecc_clamped = 0;              ///< BFECC values sent back to first order, summed
  double max_speed = 0;                ///< at the frame's end
  double cfl_speed = 0;                ///< largest speed the substeps' CFL limit counted (FluidSolver::cfl_speed)
  long unknowns = 0;                   ///< pressure unknowns of the last substep
  int stored_blocks = 0, core_blocks = 0;  ///< of the last substep
  double memory_mb = 0;                ///< the solver's sparse fields at the frame's end, MiB
  /// The figures as key/value pairs, in the order of stats.jsonl's "fluid" object.
  std::vector<std::pair<std::string, double>> fields() const;
};

struct FrameAdvance {
  int substeps = 0;
  std::vector<std::pair<std::string, double>> seconds;  ///< stage -> seconds, in stage order
  std::optional<FluidFrameStats> fluid;                 ///< none without the solver
};

}  // namespace meniscus::pipeline
