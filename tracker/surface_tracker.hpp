// The tracker's step and frame driver (paper Alg. 1): the explicit surface S advected by RK3
// and the regional level sets advected on the SRG. The topology pass (§5, §6) and the quality
// pass (§7) join it later; of §7 it runs the mesh quality operations and the RLS region
// rearrangement.
#pragma once

#include <optional>
#include <vector>

#include "tracker/advect_rls.hpp"
#include "tracker/mesh_quality.hpp"
#include "tracker/regional_level_set.hpp"
#include "tracker/surface_mesh.hpp"
#include "tracker/velocity_field.hpp"

namespace meniscus::tracker {

/// What one frame hands to renderers and exporters: one closed mesh per material present,
/// S with the contoured RLS regions (S+) appended.
struct FrameSurfaces {
  std::vector<MaterialMesh> materials;  ///< ascending material id
};

struct TrackerOptions {
  AdvectRlsOptions rls_advection;
  bool rls_redistance = true;  ///< restore d to a distance once per frame
  bool mesh_quality = true;    ///< run the §7 edge operations on S once per frame
  MeshQualityOptions quality;  ///< its lengths are relative to quality.h (the builder sets the grid's h)
};

class SurfaceTracker {
 public:
  /// `rls` may be empty (no RLS regions) or hold initialised regions.
  SurfaceTracker(SurfaceMesh initial, std::optional<RegionalLevelSet> rls = std::nullopt,
                 TrackerOptions options = {});

  /// Moves the surface by the velocity u from time t to t + dt (§4).
  void advance(const VelocityField& u, double t, double dt);
  /// Per-frame events of §7 that run after the topology pass: mesh quality operations, RLS
  /// redistancing and region rearrangement.
  void improve_and_convert();
  FrameSurfaces extract() const;

  /// Fastest speed of u over mesh vertices and RLS interface nodes at time t (for CFL).
  double max_speed(const VelocityField& u, double t) const;
  const SurfaceMesh& mesh() const { return mesh_; }
  const std::optional<RegionalLevelSet>& rls() const { return rls_; }
  /// What the last quality pass did.
  const MeshQualityStats& last_quality() const { return last_quality_; }

 private:
  SurfaceMesh mesh_;
  std::optional<RegionalLevelSet> rls_;
  TrackerOptions options_;
  MeshQualityStats last_quality_;
};

}  // namespace meniscus::tracker
