// Triangle bins in CSR form (two passes: count, then fill), queried bin by bin.
#include "tracker/triangle_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tracker/point_triangle.hpp"

namespace meniscus::tracker {

TriangleGrid::TriangleGrid(std::span<const Vec3> positions, std::span<const std::array<int, 3>> triangles,
                           double cell)
    : positions_(positions), triangles_(triangles), cell_(cell) {
  Aabb box;
  for (const auto& t : triangles) {
    for (int v : t) box.extend(positions[v]);
  }
  if (box.empty()) return;
  origin_ = box.min;
  for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, static_cast<int>(std::ceil(box.size()[a] / cell)) + 1);
  auto range = [&](const std::array<int, 3>& t, int a) {
    double lo = positions[t[0]][a], hi = lo;
    for (int v : t) lo = std::min(lo, positions[v][a]), hi = std::max(hi, positions[v][a]);
    return std::array<int, 2>{std::clamp(int((lo - origin_[a]) / cell), 0, dims_[a] - 1),
                              std::clamp(int((hi - origin_[a]) / cell), 0, dims_[a] - 1)};
  };
  const size_t bins = size_t(dims_[0]) * dims_[1] * dims_[2];
  start_.assign(bins + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    if (pass == 1) items_.resize(start_.back());
    for (size_t i = 0; i < triangles.size(); ++i) {
      const auto rx = range(triangles[i], 0), ry = range(triangles[i], 1), rz = range(triangles[i], 2);
      for (int z = rz[0]; z <= rz[1]; ++z) {
        for (int y = ry[0]; y <= ry[1]; ++y) {
          for (int x = rx[0]; x <= rx[1]; ++x) {
            const size_t b = (size_t(z) * dims_[1] + y) * dims_[0] + x;
            if (pass == 0) ++start_[b + 1];
            else items_[fill[b]++] = static_cast<int>(i);
          }
        }
      }
    }
    if (pass == 0) {
      for (size_t b = 0; b < bins; ++b) start_[b + 1] += start_[b];
    }
  }
}

template <typename F>
void TriangleGrid::for_each_near(const Vec3& p, double radius, F&& f) const {
  if (items_.empty()) return;
  std::array<int, 3> lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, static_cast<int>(std::floor((p[a] - radius - origin_[a]) / cell_)));
    hi[a] = std::min(dims_[a] - 1, static_cast<int>(std::floor((p[a] + radius - origin_[a]) / cell_)));
    if (lo[a] > hi[a]) return;
  }
  for (int z = lo[2]; z <= hi[2]; ++z) {
    for (int y = lo[1]; y <= hi[1]; ++y) {
      for (int x = lo[0]; x <= hi[0]; ++x) {
        const size_t b = (size_t(z) * dims_[1] + y) * dims_[0] + x;
        for (int k = start_[b]; k < start_[b + 1]; ++k) f(items_[k]);
      }
    }
  }
}

template <typename F>
void TriangleGrid::for_each_nearest_first(const Vec3& p, double radius, const double& best, F&& f) const {
  if (items_.empty()) return;
  // Shells of bins at Chebyshev distance k around p's bin, nearest first. Every point of shell
  // k is at least (k - 1) cells from p, and a triangle's closest point lies in one of its bins,
  // so once the best distance is within that, no unseen triangle can beat it.
  std::array<int, 3> c;
  for (int a = 0; a < 3; ++a) c[a] = static_cast<int>(std::floor((p[a] - origin_[a]) / cell_));
  const int shells = static_cast<int>(std::ceil(radius / cell_)) + 1;
  auto visit = [&](int x, int y, int z) {
    if (x < 0 || y < 0 || z < 0 || x >= dims_[0] || y >= dims_[1] || z >= dims_[2]) return;
    const size_t b = (size_t(z) * dims_[1] + y) * dims_[0] + x;
    for (int k = start_[b]; k < start_[b + 1]; ++k) f(items_[k]);
  };
  for (int k = 0; k <= shells; ++k) {
    if (k > 0 && best <= (k - 1) * cell_) return;
    for (int dz = -k; dz <= k; ++dz) {
      for (int dy = -k; dy <= k; ++dy) {
        const bool face = std::abs(dz) == k || std::abs(dy) == k;
        for (int dx = -k; dx <= k; dx += face || k == 0 ? 1 : 2 * k) visit(c[0] + dx, c[1] + dy, c[2] + dz);
      }
    }
  }
}

double TriangleGrid::distance(const Vec3& p, double radius) const {
  double best = radius;
  for_each_nearest_first(p, radius, best, [&](int i) {
    const auto& t = triangles_[i];
    best = std::min(best, point_triangle_distance(p, positions_[t[0]], positions_[t[1]], positions_[t[2]]));
  });
  return best;
}

std::vector<int> TriangleGrid::near(const Vec3& p, double radius) const {
  std::vector<int> out;
  for_each_near(p, radius, [&](int i) { out.push_back(i); });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<int> TriangleGrid::near(const Vec3& p, double radius, const std::function<bool(int)>& keep) const {
  std::vector<int> out;
  for_each_near(p, radius, [&](int i) {
    if (keep(i)) out.push_back(i);
  });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<int> TriangleGrid::along(const Vec3& a, const Vec3& b) const {
  std::vector<int> out;
  if (items_.empty()) return out;
  const Vec3 d = b - a;
  double t0 = 0, t1 = 1;  // the segment's part inside the bins' box
  for (int k = 0; k < 3; ++k) {
    const double lo = origin_[k], hi = origin_[k] + dims_[k] * cell_;
    if (d[k] == 0) {
      if (a[k] < lo || a[k] > hi) return out;
      continue;
    }
    double ta = (lo - a[k]) / d[k], tb = (hi - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return out;
  std::array<int, 3> c, step;
  std::array<double, 3> next, delta;  // t of the next bin boundary per axis, t per bin
  for (int k = 0; k < 3; ++k) {
    const double x = a[k] + t0 * d[k];
    c[k] = std::clamp(static_cast<int>(std::floor((x - origin_[k]) / cell_)), 0, dims_[k] - 1);
    step[k] = d[k] > 0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    delta[k] = d[k] != 0 ? cell_ / std::abs(d[k]) : inf;
    const double boundary = origin_[k] + (c[k] + (d[k] > 0 ? 1 : 0)) * cell_;
    next[k] = d[k] != 0 ? (boundary - a[k]) / d[k] : inf;
  }
  while (true) {
    const size_t bin = (size_t(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0];
    out.insert(out.end(), items_.begin() + start_[bin], items_.begin() + start_[bin + 1]);
    const int k = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
    if (next[k] > t1) break;
    c[k] += step[k];
    if (c[k] < 0 || c[k] >= dims_[k]) break;
    next[k] += delta[k];
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

TriangleGrid::Nearest TriangleGrid::nearest(const Vec3& p, double radius) const {
  Nearest best;
  best.distance = radius;
  for_each_nearest_first(p, radius, best.distance, [&](int i) {
    const auto& t = triangles_[i];
    const Vec3 q = closest_point_on_triangle(p, positions_[t[0]], positions_[t[1]], positions_[t[2]]);
    const double d = (p - q).norm();
    if (d < best.distance || (best.triangle < 0 && d <= radius)) best = {i, q, d};
  });
  return best;
}

}  // namespace meniscus::tracker
