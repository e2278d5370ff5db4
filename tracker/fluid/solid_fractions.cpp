// Face fractions by supersampling the solid SDF over each face square; faces farther than a
// cell from every solid surface skip the supersampling.
#include "tracker/fluid/solid_fractions.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

namespace meniscus::fluid {

SolidFractions::SolidFractions(const CellGrid& grid, const SolidSdf& sdf, bool open_top, int samples_per_axis)
    : grid_(grid), sdf_(sdf), open_top_(open_top) {
  if (!sdf) return;
  const int s = std::max(1, samples_per_axis);
  const size_t count = size_t(grid.n[0] + 1) * (grid.n[1] + 1) * (grid.n[2] + 1);
  center_solid_.assign(grid.count(), 0);
  tbb::parallel_for(0, grid.n[2], [&](int k) {
    for (int j = 0; j < grid.n[1]; ++j) {
      for (int i = 0; i < grid.n[0]; ++i) center_solid_[grid.index(i, j, k)] = sdf(grid.center(i, j, k)) < 0;
    }
  });
  for (int a = 0; a < 3; ++a) {
    fraction_[a].assign(count, 1.0f);
    const int u = (a + 1) % 3, w = (a + 2) % 3;
    tbb::parallel_for(0, grid.n[2] + 1, [&](int k) {
      for (int j = 0; j <= grid.n[1]; ++j) {
        for (int i = 0; i <= grid.n[0]; ++i) {
          Vec3 center = grid.center(i, j, k);
          center[a] -= 0.5 * grid.dx;
          const double d = sdf(center);
          float f;
          if (d > grid.dx) {
            f = 1.0f;
          } else if (d < -grid.dx) {
            f = 0.0f;
          } else {
            int open = 0;
            for (int p = 0; p < s; ++p) {
              for (int q = 0; q < s; ++q) {
                Vec3 x = center;
                x[u] += grid.dx * ((p + 0.5) / s - 0.5);
                x[w] += grid.dx * ((q + 0.5) / s - 0.5);
                open += sdf(x) > 0;
              }
            }
            f = float(open) / float(s * s);
          }
          fraction_[a][index(i, j, k)] = f;
        }
      }
    });
  }
}

double SolidFractions::distance(const Vec3& x) const {
  return sdf_ ? sdf_(x) : std::numeric_limits<double>::infinity();
}

Vec3 SolidFractions::normal(const Vec3& x) const {
  if (!sdf_) return Vec3::Zero();
  const double e = 0.25 * grid_.dx;
  Vec3 g;
  for (int a = 0; a < 3; ++a) {
    Vec3 lo = x, hi = x;
    lo[a] -= e;
    hi[a] += e;
    g[a] = sdf_(hi) - sdf_(lo);
  }
  const double n = g.norm();
  return n > 0 ? Vec3(g / n) : Vec3::Zero();
}

}  // namespace meniscus::fluid
