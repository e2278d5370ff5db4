// The simulation of one scene (DESIGN.md "one frame, as data"): the tracker, its velocity
// source, scene time and frame index. step() advances one frame (substeps §4, topology pass
// §5-6.1, quality pass §7); frame() is what the sinks are handed.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "pipeline/frame_advance.hpp"
#include "pipeline/frame_stats.hpp"
#include "pipeline/initial_surfaces.hpp"
#include "pipeline/scene_desc.hpp"
#include "pipeline/velocity_source.hpp"
#include "tracker/surface_tracker.hpp"

namespace meniscus::pipeline {

struct SimulationOptions {
  bool check = false;  ///< validate S when built and after every pass; stop at the first defect
};

/// One frame as data. `stats` repeats index, time and substeps because it is the frame's
/// stats line; sinks add their seconds to a copy of it.
struct Frame {
  int index = 0;
  double time = 0.0;  ///< index / fps
  int substeps = 0;   ///< substeps that led here from the previous frame; 0 for frame 0
  tracker::FrameSurfaces surfaces;                       ///< closed per-material meshes, S+ appended
  std::shared_ptr<const std::vector<SolidMesh>> solids;  ///< static; every frame shares them
  /// The velocity at `time` (exports sample it); owned by the Simulation, valid until its next step.
  const tracker::VelocityField* velocity = nullptr;
  FrameStats stats;
};

class Simulation {
 public:
  /// Starts at frame 0, the initial state. `scene` must outlive the simulation. Throws
  /// InvariantError when options.check finds a defect in the initial surfaces.
  Simulation(const SceneDesc& scene, InitialSurfaces initial, const SimulationOptions& options = {});
  Simulation(const Simulation&) = delete;  // the tracker holds pointers into the velocity source
  Simulation& operator=(const Simulation&) = delete;

  /// Advances one frame interval: the substeps, the topology pass, the quality pass, then the
  /// --check validation (InvariantError at the first defect).
  void step();
  /// The current frame: its surfaces (extracted now) and the statistics of the step that led to it.
  Frame frame() const;
  int frame_index() const { return frame_; }
  /// Everything the next step reads, as bytes (the tracker's and the velocity source's state,
  /// and the frame index): a run restored from them steps on exactly as this one would.
  void save_state(BinaryWriter& out) const;
  /// Restores a saved state into a simulation built from the same scene. The frame it restores
  /// has no statistics of a step (frame() reports none), so a resumed run writes only the
  /// frames after it. Throws std::runtime_error when the bytes are malformed.
  void load_state(BinaryReader& in);
  double time() const { return time_; }
  /// Substeps of the last step (0 before the first).
  int last_substeps() const { return advance_.substeps; }

 private:
  FrameStats stats_of(const tracker::FrameSurfaces& surfaces) const;
  void add_later_bodies();

  const SceneDesc& scene_;
  bool check_;
  std::shared_ptr<const std::vector<SolidMesh>> solids_;
  tracker::SurfaceTracker tracker_;
  VelocitySource velocity_;
  std::vector<InitialSurfaces::Later> later_;  // bodies that join S at their start frame
  int frame_ = 0;
  double time_ = 0.0;  // frame_ * (1 / fps), from frame_ so that no rounding error accumulates
  FrameAdvance advance_;                            // what the last step's substeps did
  std::optional<tracker::TopologyStats> topology_;  // the last step's topology pass
  std::map<tracker::MaterialId, tracker::StageVolumes> volume_changes_;  // the last step's, per stage
  tracker::ParticleStats particle_stats_;                                // the last step's
  tracker::ConversionStats conversions_;                                 // the last step's
};

}  // namespace meniscus::pipeline
