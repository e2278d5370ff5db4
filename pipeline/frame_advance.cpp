// The fluid figures of a frame as key/value pairs for stats.jsonl (paper §4 solver), so that
// FrameStats serializes them without knowing their fields.
#include "pipeline/frame_advance.hpp"

namespace meniscus::pipeline {

std::vector<std::pair<std::string, double>> FluidFrameStats::fields() const {
  // The key order of stats.jsonl lines as they have always been written: keep it.
  return {{"pressure_iterations", pressure_iterations},
          {"worst_relative_residual", worst_relative_residual},
          {"worst_divergence", worst_divergence},
          {"bfecc_clamped", bfecc_clamped},
          {"max_speed", max_speed},
          {"unknowns", unknowns},
          {"stored_blocks", stored_blocks},
          {"core_blocks", core_blocks},
          {"memory_mb", memory_mb},
          {"cfl_speed", cfl_speed}};
}

}  // namespace meniscus::pipeline
