// Volume control (Kim, Liu, Llamas, Jiao, Rossignac 2007, "Simulation of bubbles in foam with
// the volume control method"): each liquid's relative volume error drives a target
// divergence for its cells in the pressure projection, through a PI controller. The trilinear
// velocity the mesh samples is not divergence-free where the phases' velocities part within a
// cell (a liquid flung through air, pressed along a wall), and the mesh integrates that into a
// drift of its volume; the controller returns each liquid to the volume it started with.
#pragma once

#include <map>
#include <vector>

#include "tracker/surface_mesh.hpp"

namespace meniscus {
class BinaryWriter;
class BinaryReader;
}  // namespace meniscus

namespace meniscus::fluid {

class VolumeControl {
 public:
  /// `time_constant` (s): how fast an error is taken back, but never faster than two steps
  /// (a larger gain would overshoot); the integral term is critically damped against it.
  explicit VolumeControl(double time_constant) : kp_(1.0 / time_constant) {}

  /// Target divergence (1/s) per material id (0 for air, solids and liquids without a target),
  /// from each liquid's volume now, for a step of dt. The first volume seen of a liquid is its
  /// target.
  std::vector<double> targets(const std::map<tracker::MaterialId, double>& volumes, int material_count, double dt);
  /// A body of `volume` joined liquid m: its target grows by as much (a liquid not seen yet
  /// takes its first volume as its target anyway).
  void add_volume(tracker::MaterialId m, double volume) {
    if (auto it = target_.find(m); it != target_.end()) it->second += volume;
  }
  /// Targets and integrals, for checkpoints (fluid_state.cpp).
  void save_state(BinaryWriter& out) const;
  void load_state(BinaryReader& in);

 private:
  double kp_;
  std::map<tracker::MaterialId, double> target_, integral_;
};

}  // namespace meniscus::fluid
