// The scene's velocity source and how it advances the tracker over one frame: an analytic
// field in fixed or CFL-limited substeps, or the fluid solver coupled to the tracker each
// substep (DESIGN.md "one frame, as data": u = source.step(tracker.material_field(), dt)).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/frame_advance.hpp"
#include "pipeline/initial_surfaces.hpp"
#include "pipeline/scene_desc.hpp"
#include "tracker/cell_materials.hpp"
#include "tracker/fluid/volume_control.hpp"
#include "tracker/surface_tracker.hpp"
#include "tracker/velocity_field.hpp"

namespace meniscus::pipeline {

std::unique_ptr<tracker::VelocityField> make_velocity_field(const SceneDesc& scene);

class VelocitySource {
 public:
  /// Builds the analytic field or the fluid solver, whose containers are the scene's solids
  /// (analytic shapes by their signed distance, mesh files by voxelization).
  VelocitySource(const SceneDesc& scene, const std::vector<SolidMesh>& solids);
  ~VelocitySource();
  /// Moves the tracker from t to t + dt_frame.
  FrameAdvance advance_frame(tracker::SurfaceTracker& tracker, double t, double dt_frame);
  /// The velocity now: the analytic field, or the solver's latest (for back-tracing).
  const tracker::VelocityField& field() const;
  /// The fluid's containers (null without the solver or without solids).
  const fluid::SolidFractions* solids() const {
    return solver_ && solver_->solids().has_solids() ? &solver_->solids() : nullptr;
  }
  /// A body of `volume` joined liquid m (a later body): the volume control keeps it.
  void add_liquid_volume(tracker::MaterialId m, double volume) {
    if (volume_control_) volume_control_->add_volume(m, volume);
  }
  /// The solver's and the volume control's state (nothing for an analytic field, which is a
  /// function of time alone), for checkpoints.
  void save_state(BinaryWriter& out) const;
  void load_state(BinaryReader& in);

 private:
  const SceneDesc& scene_;
  std::unique_ptr<tracker::VelocityField> field_;
  std::optional<tracker::CellMaterialSampler> sampler_;
  std::optional<fluid::FluidSolver> solver_;
  std::optional<fluid::VolumeControl> volume_control_;
};

/// The fluid grid of a scene: `fluid_resolution` cells (default half the scene's) along the
/// domain's longest axis, at least 2 along every axis, starting at the domain's minimum.
tracker::CellGrid fluid_grid(const SceneDesc& scene);

/// Density per tracker material id (air at kAir; solids 0: they are not phases).
std::vector<double> phase_densities(const SceneDesc& scene);

}  // namespace meniscus::pipeline
