// Lagrangian advection of the mesh vertices of S with third-order Runge-Kutta (paper §4):
// vertices move, connectivity does not change.
#pragma once

#include <vector>

#include "tracker/surface_mesh.hpp"
#include "tracker/velocity_field.hpp"

namespace meniscus::tracker {

/// One step of the three-stage, third-order strong-stability-preserving Runge-Kutta scheme
/// (Shu & Osher) for dx/dt = u(x, t), from time t to t + dt.
Vec3 rk3_step(const VelocityField& u, const Vec3& x, double t, double dt);

/// Moves every vertex of S that is not solid by one RK3 step, in parallel (each vertex is
/// independent, so the result does not depend on the thread count).
/// With `old`, the new positions are written into *old and swapped in, so that *old holds the
/// positions before the step (kept for the next topology pass without a copy).
void advect_mesh(SurfaceMesh& mesh, const VelocityField& u, double t, double dt, std::vector<Vec3>* old = nullptr);

}  // namespace meniscus::tracker
