// BFECC on MAC faces; RK2 backtraces through the frozen velocity of the step's start.
#include "tracker/fluid/advect_velocity.hpp"

#include <tbb/parallel_for.h>

#include <atomic>

namespace meniscus::fluid {
namespace {

// One semi-Lagrangian step of `src` through `vel` (the advecting field) over dt; with lo/hi,
// also the stencil range of `range_of` at each departure point.
std::array<std::vector<double>, 3> semi_lagrangian(const MacVelocity& vel, const std::array<std::vector<double>, 3>& src,
                                                   double dt, std::array<std::vector<double>, 3>* lo = nullptr,
                                                   std::array<std::vector<double>, 3>* hi = nullptr,
                                                   const std::array<std::vector<double>, 3>* range_of = nullptr) {
  std::array<std::vector<double>, 3> out;
  const BlockLayout& L = vel.layout;
  for (int a = 0; a < 3; ++a) {
    out[a].assign(L.value_count(), 0.0);
    if (lo) (*lo)[a].assign(L.value_count(), 0.0), (*hi)[a].assign(L.value_count(), 0.0);
  }
  tbb::parallel_for(0, L.stored_count(), [&](int s) {
    for (long o = long(s) * BlockLayout::kCells; o < long(s + 1) * BlockLayout::kCells; ++o) {
      const Ijk p = L.point(o);
      for (int a = 0; a < 3; ++a) {
        const Vec3 x = vel.face_position(a, p);
        const Vec3 mid = x - 0.5 * dt * vel.sample(x);
        const Vec3 dep = x - dt * vel.sample(mid);
        out[a][o] = vel.sample(a, src[a], dep);
        if (lo) vel.sample(a, (*range_of)[a], dep, &(*lo)[a][o], &(*hi)[a][o]);
      }
    }
  });
  return out;
}

}  // namespace

long advect_velocity(MacVelocity& vel, double dt, const AdvectVelocityOptions& options) {
  if (!options.bfecc) {
    vel.u = semi_lagrangian(vel, vel.u, dt);
    return 0;
  }
  const auto forward = semi_lagrangian(vel, vel.u, dt);
  const auto back = semi_lagrangian(vel, forward, -dt);
  std::array<std::vector<double>, 3> corrected;
  for (int a = 0; a < 3; ++a) {
    corrected[a].resize(vel.u[a].size());
    for (size_t o = 0; o < corrected[a].size(); ++o) corrected[a][o] = vel.u[a][o] + 0.5 * (vel.u[a][o] - back[a][o]);
  }
  std::array<std::vector<double>, 3> lo, hi;
  auto result = semi_lagrangian(vel, corrected, dt, &lo, &hi, &vel.u);
  long clamped = 0;
  for (int a = 0; a < 3; ++a) {
    for (size_t o = 0; o < result[a].size(); ++o) {
      if (result[a][o] < lo[a][o] || result[a][o] > hi[a][o]) {
        result[a][o] = forward[a][o];
        ++clamped;
      }
    }
  }
  vel.u = std::move(result);
  return clamped;
}

}  // namespace meniscus::fluid
