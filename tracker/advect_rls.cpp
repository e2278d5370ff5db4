// Semi-Lagrangian and BFECC advection of RLS pairs on the SRG.
#include "tracker/advect_rls.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "tracker/advect_mesh.hpp"

namespace meniscus::tracker {
namespace {

using LevelValues = RegionalLevelSet::LevelValues;

// Value at a G_old point with trilinear weights, and the range of the stencil's values seen
// from the result's code (for BFECC's clamp).
struct Sampled {
  RlsValue value;
  double lo, hi;
};

Sampled sample_with_range(const Srg& grid, const LevelValues& values, const Vec3& x) {
  const Srg::Stencil s = grid.locate(x);
  std::array<WeightedRls, 8> terms;
  for (int c = 0; c < 8; ++c) terms[c] = {values[s.level][s.nodes[c]], s.weights[c]};
  Sampled out{weighted_sum(terms), 0, 0};
  out.lo = out.hi = signed_towards(terms[0].value, out.value.code);
  for (int c = 1; c < 8; ++c) {
    const double v = signed_towards(terms[c].value, out.value.code);
    out.lo = std::min(out.lo, v), out.hi = std::max(out.hi, v);
  }
  return out;
}

// BFECC's error correction phi_n - (phi_bar - phi_n) / 2, in the two-phase view of the node's
// own code: Eq. 10 gives |phi_bar - phi_n| and the codes tell on which side phi_bar lies.
RlsValue correct(RlsValue n, RlsValue bar) {
  const double s = 1.5 * n.d - 0.5 * signed_towards(bar, n.code);
  if (s >= 0) return {n.code, s};
  if (bar.code != n.code) return {bar.code, -s};
  return {n.code, 0.0};  // overshoot with no other code in sight: stay on the interface
}

double lagrange(double t, int i) {  // 4-point weights on nodes -1, 0, 1, 2
  switch (i) {
    case 0: return -t * (t - 1) * (t - 2) / 6;
    case 1: return (t + 1) * (t - 1) * (t - 2) / 2;
    case 2: return -(t + 1) * t * (t - 2) / 2;
    default: return (t + 1) * t * (t - 1) / 6;
  }
}

template <class F>
void for_nodes(const Srg& grid, int level, F&& f) {
  tbb::parallel_for(tbb::blocked_range<int>(0, grid.node_count(level), 512), [&](const auto& r) {
    for (int i = r.begin(); i != r.end(); ++i) f(i);
  });
}

}  // namespace

RlsValue sample_cubic(const Srg& grid, const LevelValues& values, const Vec3& x) {
  const Sampled lin = sample_with_range(grid, values, x);
  const Srg::Stencil s = grid.locate(x);
  const int l = s.level;
  const Vec3 local = (x - grid.origin()) / grid.spacing(l);
  const Ijk b = grid.node_coord(l, s.nodes[0]);
  const Vec3 t(local[0] - b[0], local[1] - b[1], local[2] - b[2]);
  std::array<std::array<double, 4>, 3> w;
  for (int a = 0; a < 3; ++a) {
    for (int i = 0; i < 4; ++i) w[a][i] = lagrange(std::clamp(t[a], 0.0, 1.0), i);
  }
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) {
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 4; ++i) {
        const int n = grid.find_node(l, {b[0] + i - 1, b[1] + j - 1, b[2] + k - 1});
        if (n < 0) return lin.value;  // stencil leaves the level: stay trilinear
        sum += w[0][i] * w[1][j] * w[2][k] * signed_towards(values[l][n], lin.value.code);
      }
    }
  }
  if (sum < 0 || sum < lin.lo || sum > lin.hi) return lin.value;  // monotone fallback
  return {lin.value.code, sum};
}

void advect_rls(RegionalLevelSet& rls, const VelocityField& u, double t, double dt,
                const AdvectRlsOptions& options) {
  const Srg& old_grid = rls.grid();
  const LevelValues& phi = rls.values();

  // G_new: the band around the interfaces where they can be after the step, at most as far
  // as the fastest band point moves.
  double umax = 0.0;
  for (int i = 0; i < old_grid.node_count(Srg::kFinest); ++i) {
    if (phi[Srg::kFinest][i].d < rls.options().band * old_grid.h()) {
      umax = std::max(umax, u.at(old_grid.node_position(Srg::kFinest, i), t).norm());
    }
  }
  Srg new_grid = old_grid;
  new_grid.refine(RegionalLevelSet::band_levels(old_grid, phi, rls.options().band, umax * std::abs(dt)));

  auto back = [&](const Vec3& x) { return rk3_step(u, x, t + dt, -dt); };
  auto fore = [&](const Vec3& x) { return rk3_step(u, x, t, dt); };
  LevelValues next;
  for (int l = 0; l < Srg::kLevels; ++l) next[l].resize(new_grid.node_count(l));

  if (options.scheme != RlsScheme::bfecc) {
    const bool cubic = options.scheme == RlsScheme::sl_cubic;
    for (int l = 0; l < Srg::kLevels; ++l) {
      for_nodes(new_grid, l, [&](int i) {
        const Vec3 y = back(new_grid.node_position(l, i));
        next[l][i] = cubic ? sample_cubic(old_grid, phi, y) : RegionalLevelSet::sample(old_grid, phi, y);
      });
    }
  } else {
    // Eq. 9 steps 1-3 on G_old: forward, backward, error correction.
    LevelValues star, corrected;
    for (int l = 0; l < Srg::kLevels; ++l) {
      star[l].resize(old_grid.node_count(l));
      for_nodes(old_grid, l, [&](int i) {
        star[l][i] = RegionalLevelSet::sample(old_grid, phi, back(old_grid.node_position(l, i)));
      });
    }
    for (int l = 0; l < Srg::kLevels; ++l) {
      corrected[l].resize(old_grid.node_count(l));
      for_nodes(old_grid, l, [&](int i) {
        const RlsValue bar = RegionalLevelSet::sample(old_grid, star, fore(old_grid.node_position(l, i)));
        corrected[l][i] = correct(phi[l][i], bar);
      });
    }
    // Step 4 onto G_new, in the h band; first order on the coarser levels. The result is
    // clamped to the range of phi_n's stencil, reverting to first order where it leaves it.
    for (int l = 0; l < Srg::kLevels; ++l) {
      for_nodes(new_grid, l, [&](int i) {
        const Vec3 y = back(new_grid.node_position(l, i));
        const Sampled sl = sample_with_range(old_grid, phi, y);
        if (l != Srg::kFinest) {
          next[l][i] = sl.value;
          return;
        }
        const RlsValue v = RegionalLevelSet::sample(old_grid, corrected, y);
        const double sv = signed_towards(v, sl.value.code);
        next[l][i] = (sv < sl.lo || sv > sl.hi) ? sl.value : v;
      });
    }
  }
  RegionalLevelSet::restrict_to_coarse(new_grid, next);
  rls.assign(std::move(new_grid), std::move(next));
}

}  // namespace meniscus::tracker
