// BFECC on MAC faces; RK2 backtraces through the frozen velocity of the step's start. The
// first forward pass keeps its departure points for the corrected pass, which would trace the
// same paths again.
#include "tracker/fluid/advect_velocity.hpp"

#include <tbb/parallel_for.h>

namespace meniscus::fluid {
namespace {

using Field = std::array<std::vector<double>, 3>;
using Departures = std::array<std::vector<std::array<float, 3>>, 3>;

// Velocity at the position of face (p, a): the face's own component, the others averaged
// from the four faces around it (what trilinear sampling gives there, with fewer loads).
Vec3 velocity_at_face(const MacVelocity& vel, int a, const Ijk& p, long o) {
  const BlockLayout& L = vel.layout;
  Vec3 v;
  v[a] = vel.u[a][o];
  for (int d = 0; d < 3; ++d) {
    if (d == a) continue;
    // Component d lives at (p - e_d / 2); face (p, a) sits at (p - e_a / 2): the four d-faces
    // around it are p, p + e_d, p - e_a, p - e_a + e_d.
    double sum = 0;
    int count = 0;
    for (int s = 0; s < 4; ++s) {
      Ijk q = p;
      if (s & 1) ++q[d];
      if (s & 2) --q[a];
      const long oq = L.offset(q[0], q[1], q[2]);
      if (oq >= 0) sum += vel.u[d][oq];
      ++count;
    }
    v[d] = sum / count;
  }
  return v;
}

// One semi-Lagrangian step of `src` through `vel` over dt. Departure points are written to
// `keep` when given, or read from `reuse` instead of tracing.
Field semi_lagrangian(const MacVelocity& vel, const Field& src, double dt, Departures* keep = nullptr,
                      const Departures* reuse = nullptr, Field* lo = nullptr, Field* hi = nullptr,
                      const Field* range_of = nullptr) {
  const BlockLayout& L = vel.layout;
  Field out;
  for (int a = 0; a < 3; ++a) {
    out[a].assign(L.value_count(), 0.0);
    if (keep) (*keep)[a].resize(L.value_count());
    if (lo) (*lo)[a].assign(L.value_count(), 0.0), (*hi)[a].assign(L.value_count(), 0.0);
  }
  tbb::parallel_for(0, L.stored_count(), [&](int s) {
    for (long o = long(s) * BlockLayout::kCells; o < long(s + 1) * BlockLayout::kCells; ++o) {
      const Ijk p = L.point(o);
      for (int a = 0; a < 3; ++a) {
        Vec3 dep;
        if (reuse) {
          const auto& d = (*reuse)[a][o];
          dep = Vec3(d[0], d[1], d[2]);
        } else {
          const Vec3 x = vel.face_position(a, p);
          const Vec3 mid = x - 0.5 * dt * velocity_at_face(vel, a, p, o);
          dep = x - dt * vel.sample(mid);
          if (keep) (*keep)[a][o] = {float(dep[0]), float(dep[1]), float(dep[2])};
        }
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
  Departures departures;
  const Field forward = semi_lagrangian(vel, vel.u, dt, &departures);
  const Field back = semi_lagrangian(vel, forward, -dt);
  Field corrected;
  for (int a = 0; a < 3; ++a) {
    corrected[a].resize(vel.u[a].size());
    for (size_t o = 0; o < corrected[a].size(); ++o) corrected[a][o] = vel.u[a][o] + 0.5 * (vel.u[a][o] - back[a][o]);
  }
  Field lo, hi;
  Field result = semi_lagrangian(vel, corrected, dt, nullptr, &departures, &lo, &hi, &vel.u);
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
