// The tracker's step and frame driver (paper Alg. 1). This first version advects the explicit
// surface S only; the topology pass (§5, §6) and the quality pass (§7) join it later.
#pragma once

#include <vector>

#include "tracker/surface_mesh.hpp"
#include "tracker/velocity_field.hpp"

namespace meniscus::tracker {

/// What one frame hands to renderers and exporters: one closed mesh per material present.
struct FrameSurfaces {
  std::vector<MaterialMesh> materials;  ///< ascending material id
};

class SurfaceTracker {
 public:
  explicit SurfaceTracker(SurfaceMesh initial);

  /// Moves the surface by the velocity u from time t to t + dt (RK3, §4).
  void advance(const VelocityField& u, double t, double dt);
  FrameSurfaces extract() const;
  const SurfaceMesh& mesh() const { return mesh_; }

 private:
  SurfaceMesh mesh_;
};

}  // namespace meniscus::tracker
