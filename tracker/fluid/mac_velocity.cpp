// Trilinear sampling of MAC components on the block grid.
#include "tracker/fluid/mac_velocity.hpp"

#include <algorithm>
#include <cmath>

namespace meniscus::fluid {

double MacVelocity::sample(int a, const std::vector<double>& field, const Vec3& x, double* lo, double* hi) const {
  const CellGrid& g = layout.grid();
  // Face lattice coordinates of component a, clamped to the faces of the domain.
  Vec3 q = (x - g.first_center) / g.dx;
  q[a] += 0.5;
  int base[3];
  double f[3];
  for (int d = 0; d < 3; ++d) {
    const int top = d == a ? g.n[d] : g.n[d] - 1;
    const double c = std::isfinite(q[d]) ? std::clamp(q[d], 0.0, double(top)) : 0.0;
    base[d] = std::min(static_cast<int>(c), std::max(top - 1, 0));
    f[d] = c - base[d];
  }
  double v[8];
  constexpr int M = BlockLayout::kSize - 1;
  if ((base[0] & M) < M && (base[1] & M) < M && (base[2] & M) < M) {
    // All eight corners in one block (the common case): one table lookup.
    const long o = layout.offset(base[0], base[1], base[2]);
    for (int c = 0; c < 8; ++c) {
      v[c] = o < 0 ? 0.0 : field[o + (c & 1) + (c >> 1 & 1) * BlockLayout::kSize + (c >> 2 & 1) * BlockLayout::kSize * BlockLayout::kSize];
    }
  } else {
    for (int c = 0; c < 8; ++c) {
      const long o = layout.offset(base[0] + (c & 1), base[1] + (c >> 1 & 1), base[2] + (c >> 2 & 1));
      v[c] = o < 0 ? 0.0 : field[o];
    }
  }
  const double x00 = v[0] + f[0] * (v[1] - v[0]), x10 = v[2] + f[0] * (v[3] - v[2]);
  const double x01 = v[4] + f[0] * (v[5] - v[4]), x11 = v[6] + f[0] * (v[7] - v[6]);
  const double y0 = x00 + f[1] * (x10 - x00), y1 = x01 + f[1] * (x11 - x01);
  const double sum = y0 + f[2] * (y1 - y0);
  if (!lo) return sum;
  double mn = v[0], mx = v[0];
  for (int c = 1; c < 8; ++c) mn = std::min(mn, v[c]), mx = std::max(mx, v[c]);
  if (lo) *lo = mn;
  if (hi) *hi = mx;
  return sum;
}

}  // namespace meniscus::fluid
