// Where each material's volume goes: the change of every material's enclosed mesh volume
// (paper Eq. 1), booked to the stage that made it (advection, topology pass, quality pass,
// pinching and debris removal), so that a gain or a loss is seen where it happens.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tracker/surface_mesh.hpp"
#include "tracker/velocity_field.hpp"

namespace meniscus::tracker {

/// Enclosed volume of every material's part of S (materials with triangles), in one sweep.
std::map<MaterialId, double> material_volumes(const SurfaceMesh& mesh);

enum class VolumeStage { advection, topology, quality, cleanup, conversion, rupture, restoration };

/// Volume changes by stage, in the units of the volumes.
struct StageVolumes {
  double advection = 0, topology = 0, quality = 0, cleanup = 0;
  /// Handed to the RLS (negative) or taken back from it (positive), §7: not lost.
  double conversion = 0;
  /// Handed to droplets (negative) by sheets that ruptured in a topology pass: not lost.
  double rupture = 0;
  /// Given back to the free surfaces after a topology pass (TrackerOptions::restore_volume).
  double restoration = 0;
  /// What advection would have changed had it moved S exactly with the velocity it samples:
  /// the flux dt * sum(u . n A) through the material's triangles (the divergence of the
  /// sampled field inside), only when the tracker's sample_flux is on. Not part of total().
  double sampled_flux = 0;
  double total() const { return advection + topology + quality + cleanup + conversion + rupture + restoration; }
  std::vector<std::pair<std::string, double>> fields() const;
  StageVolumes& operator+=(const StageVolumes& o);
};

class VolumeLedger {
 public:
  /// Starts from the volumes of S now.
  void reset(const SurfaceMesh& mesh) { last_ = liquids(mesh); }
  /// Books the change since the last record (or reset) to `stage`.
  void record(VolumeStage stage, const SurfaceMesh& now);
  /// Moves `change` of material m's booked change from one stage to another (a stage that
  /// recorded it together with another's).
  void rebook(MaterialId m, double change, VolumeStage from, VolumeStage to);
  /// Books dt times the flux of u at time t through every material's mesh (sampled_flux).
  void record_flux(const SurfaceMesh& mesh, const VelocityField& u, double t, double dt);
  /// What was booked since the last take, per material, and starts anew.
  std::map<MaterialId, StageVolumes> take() { return std::exchange(booked_, {}); }
  /// The volumes last recorded and what is booked, for checkpoints (tracker_state.cpp).
  const std::map<MaterialId, double>& last() const { return last_; }
  const std::map<MaterialId, StageVolumes>& booked() const { return booked_; }
  void restore(std::map<MaterialId, double> last, std::map<MaterialId, StageVolumes> booked) {
    last_ = std::move(last);
    booked_ = std::move(booked);
  }

 private:
  /// material_volumes without the S+ of RLS regions (kRegionSurface on).
  static std::map<MaterialId, double> liquids(const SurfaceMesh& mesh);
  std::map<MaterialId, double> last_;
  std::map<MaterialId, StageVolumes> booked_;
};

}  // namespace meniscus::tracker
