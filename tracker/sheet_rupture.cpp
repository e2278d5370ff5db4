// Thin-sheet detection by short rays from every triangle into its material, and the droplets a
// rupture sheds.
#include "tracker/sheet_rupture.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <map>
#include <optional>

#include "tracker/triangle_grid.hpp"

namespace meniscus::tracker {
namespace {

// Distance along the ray o + s d (|d| = 1) to triangle abc, if it is hit at s in (0, reach].
std::optional<double> ray_hit(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c,
                              double reach) {
  const Vec3 e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-30) return std::nullopt;
  const Vec3 s = o - a;
  const double u = s.dot(p) / det;
  if (u < 0 || u > 1) return std::nullopt;
  const Vec3 q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < 0 || u + v > 1) return std::nullopt;
  const double dist = e2.dot(q) / det;
  if (dist <= 0 || dist > reach) return std::nullopt;
  return dist;
}

}  // namespace

std::vector<Ijk> thin_sheet_cells(const SurfaceMesh& mesh, const MarkedCells& lattice, double thickness) {
  const auto& p = mesh.positions();
  const auto& tris = mesh.triangles();
  const std::vector<std::array<int, 3>> corners = triangle_corners(mesh);
  const TriangleGrid grid(p, corners, std::max(thickness, 0.5 * lattice.spacing()));
  std::vector<char> thin(tris.size(), 0);
  tbb::parallel_for(size_t(0), tris.size(), [&](size_t i) {
    const Triangle& t = tris[i];
    const Vec3 n = (p[t.v[1]] - p[t.v[0]]).cross(p[t.v[2]] - p[t.v[0]]);
    if (!(n.norm() > 0)) return;
    const Vec3 d = -n.normalized(), o = (p[t.v[0]] + p[t.v[1]] + p[t.v[2]]) / 3.0;
    // The nearest crossing decides: leaving through a far side means a thin sheet; meeting a
    // surface that faces the ray (a fold, another body inside) means it is not.
    double nearest = thickness;
    bool leaves = false;
    for (int j : grid.near(o, thickness)) {
      const Triangle& u = tris[j];
      if (u.material != t.material || static_cast<size_t>(j) == i) continue;
      if (std::find_first_of(u.v.begin(), u.v.end(), t.v.begin(), t.v.end()) != u.v.end()) continue;
      const auto s = ray_hit(o, d, p[u.v[0]], p[u.v[1]], p[u.v[2]], nearest);
      if (!s) continue;
      nearest = *s;
      const Vec3 m = (p[u.v[1]] - p[u.v[0]]).cross(p[u.v[2]] - p[u.v[0]]);
      leaves = m.dot(d) > 0.5 * m.norm();  // facing the way the ray goes, within 60 degrees
    }
    thin[i] = leaves;
  });
  std::vector<Ijk> cells;
  for (size_t i = 0; i < tris.size(); ++i) {
    if (!thin[i]) continue;
    const Triangle& t = tris[i];
    cells.push_back(lattice.cell_of((p[t.v[0]] + p[t.v[1]] + p[t.v[2]]) / 3.0));
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

std::vector<RemovedPiece> rupture_droplets(const RemeshStats& erased, const MarkedCells& lattice) {
  struct Sum {
    Vec3 position = Vec3::Zero();
    int count = 0;
  };
  std::map<MaterialId, std::map<Ijk, Sum>> cells;
  std::map<MaterialId, int> totals;
  for (const auto& [m, x] : erased.erased) {
    Sum& s = cells[m][lattice.cell_of(x)];
    s.position += x;
    ++s.count;
    ++totals[m];
  }
  std::vector<RemovedPiece> out;
  for (const auto& [m, dv] : erased.volume_change) {
    if (!(dv < 0) || !cells.count(m)) continue;
    for (const auto& [cell, s] : cells.at(m)) {
      out.push_back({m, -dv * s.count / totals.at(m), s.position / s.count});
    }
  }
  return out;
}

}  // namespace meniscus::tracker
