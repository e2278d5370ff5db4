// RK3 (SSP, Shu & Osher 1988) vertex advection of the explicit surface, paper §4.
#include "tracker/advect_mesh.hpp"

#include <tbb/parallel_for.h>

namespace meniscus::tracker {

Vec3 rk3_step(const VelocityField& u, const Vec3& x, double t, double dt) {
  const Vec3 x1 = x + dt * u.at(x, t);
  const Vec3 x2 = 0.75 * x + 0.25 * (x1 + dt * u.at(x1, t + dt));
  return x / 3.0 + (2.0 / 3.0) * (x2 + dt * u.at(x2, t + 0.5 * dt));
}

void advect_mesh(SurfaceMesh& mesh, const VelocityField& u, double t, double dt, std::vector<Vec3>* old) {
  const auto from = mesh.mutable_positions();
  if (old) old->resize(from.size());
  const std::span<Vec3> to = old ? std::span<Vec3>(*old) : from;
  const auto& mat = mesh.vertex_materials();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, from.size(), 1024), [&](const auto& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) to[i] = mat[i] != kSolid ? rk3_step(u, from[i], t, dt) : from[i];
  });
  if (old) mesh.swap_positions(*old);
}

}  // namespace meniscus::tracker
