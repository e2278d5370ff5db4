// Edge-triangle piercing tests between nearby triangles of different materials, in parallel
// over the triangles; each pair is tested once, from its lower index.
#include "tracker/crossing_materials.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <optional>

#include "tracker/triangle_grid.hpp"

namespace meniscus::tracker {
namespace {

// Where segment pq passes through triangle abc (its edges included), both ends off its plane on
// opposite sides by a margin relative to the triangle's size, so that coplanar pairs and a
// segment ending on the triangle do not count.
std::optional<Vec3> pierce(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double area2 = n.norm();
  if (!(area2 > 0)) return std::nullopt;
  const double size = std::sqrt(area2);
  const double dp = n.dot(p - a) / area2, dq = n.dot(q - a) / area2;  // signed distances
  const double eps = 1e-9 * size;
  if (!((dp > eps && dq < -eps) || (dp < -eps && dq > eps))) return std::nullopt;
  const Vec3 x = p + (q - p) * (dp / (dp - dq));
  // Barycentric coordinates by sub-triangle areas along n.
  const double u = n.dot((c - b).cross(x - b)) / (area2 * area2);
  const double v = n.dot((a - c).cross(x - c)) / (area2 * area2);
  const double w = 1 - u - v;
  // On an edge counts: two mirrored triangles cross edge on edge.
  if (u < 0 || v < 0 || w < 0) return std::nullopt;
  return x;
}

bool shares_position(const std::array<Vec3, 3>& s, const std::array<Vec3, 3>& t) {
  for (const Vec3& a : s) {
    for (const Vec3& b : t) {
      if (a == b) return true;
    }
  }
  return false;
}

bool boxes_overlap(const std::array<Vec3, 3>& s, const std::array<Vec3, 3>& t) {
  for (int k = 0; k < 3; ++k) {
    const double s_lo = std::min({s[0][k], s[1][k], s[2][k]}), s_hi = std::max({s[0][k], s[1][k], s[2][k]});
    const double t_lo = std::min({t[0][k], t[1][k], t[2][k]}), t_hi = std::max({t[0][k], t[1][k], t[2][k]});
    if (s_hi < t_lo || t_hi < s_lo) return false;
  }
  return true;
}

// A point where s and t cross: an edge of one through the other.
std::optional<Vec3> crossing(const std::array<Vec3, 3>& s, const std::array<Vec3, 3>& t) {
  for (int e = 0; e < 3; ++e) {
    if (auto x = pierce(s[e], s[(e + 1) % 3], t[0], t[1], t[2])) return x;
    if (auto x = pierce(t[e], t[(e + 1) % 3], s[0], s[1], s[2])) return x;
  }
  return std::nullopt;
}

}  // namespace

std::vector<Ijk> crossing_material_cells(const SurfaceMesh& mesh, const MarkedCells& lattice) {
  const auto& p = mesh.positions();
  const auto& tris = mesh.triangles();
  if (tris.empty() || mesh.materials().size() < 2) return {};
  const std::vector<std::array<int, 3>> corners = triangle_corners(mesh);
  const TriangleGrid grid(p, corners, 0.5 * lattice.spacing());  // bins about a triangle wide
  std::vector<std::vector<Ijk>> found(tris.size());
  tbb::parallel_for(size_t(0), tris.size(), [&](size_t i) {
    const Triangle& t = tris[i];
    const std::array<Vec3, 3> s{p[t.v[0]], p[t.v[1]], p[t.v[2]]};
    const Vec3 centre = (s[0] + s[1] + s[2]) / 3.0;
    const double reach = std::max({(s[0] - centre).norm(), (s[1] - centre).norm(), (s[2] - centre).norm()});
    const auto other = [&](int j) { return static_cast<size_t>(j) > i && tris[j].material != t.material; };
    for (int j : grid.near(centre, reach, other)) {
      const std::array<Vec3, 3> u{p[tris[j].v[0]], p[tris[j].v[1]], p[tris[j].v[2]]};
      if (!boxes_overlap(s, u) || shares_position(s, u)) continue;
      if (const auto x = crossing(s, u)) found[i].push_back(lattice.cell_of(*x));
    }
  });
  std::vector<Ijk> cells;
  for (const auto& f : found) cells.insert(cells.end(), f.begin(), f.end());
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

}  // namespace meniscus::tracker
