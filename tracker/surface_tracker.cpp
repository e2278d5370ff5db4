// Tracker driver: advection of S per substep and per-frame extraction of material meshes.
#include "tracker/surface_tracker.hpp"

#include "tracker/advect_mesh.hpp"

namespace meniscus::tracker {

SurfaceTracker::SurfaceTracker(SurfaceMesh initial) : mesh_(std::move(initial)) {}

void SurfaceTracker::advance(const VelocityField& u, double t, double dt) {
  advect_mesh(mesh_, u, t, dt);
}

FrameSurfaces SurfaceTracker::extract() const {
  FrameSurfaces out;
  for (MaterialId m : mesh_.materials()) out.materials.push_back(mesh_.material_mesh(m));
  return out;
}

}  // namespace meniscus::tracker
