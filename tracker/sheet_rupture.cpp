// Thin-sheet detection by short rays from every triangle into its material, and the droplets a
// rupture, or a remeshing that erased liquid, sheds.
#include "tracker/sheet_rupture.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <map>
#include <optional>
#include <set>

#include "tracker/point_triangle.hpp"
#include "tracker/triangle_grid.hpp"

namespace meniscus::tracker {
namespace {

// The 2h node at p if it lies inside its liquid twice or more (two drops of one liquid overlapping).
const NodeState* counted_twice(const Srg& grid, const Voxelization& vox, const Ijk& p) {
  const int n = grid.find_node(Srg::kMeshLevel, p);
  const NodeState* s = n >= 0 ? &vox.states[Srg::kMeshLevel][n] : nullptr;
  return s && s->kind == NodeState::Kind::self_intersecting && s->counter > 1 ? s : nullptr;
}

// Whether a corner of x's 2h cell was inside m twice.
bool overlapped_there(const Srg& grid, const Voxelization& vox, const MarkedCells& lattice, MaterialId m, const Vec3& x) {
  const Ijk c = lattice.cell_of(x);
  for (int k = 0; k < 8; ++k) {
    const NodeState* s = counted_twice(grid, vox, cell_corner(c, k));
    if (s && s->material == m) return true;
  }
  return false;
}

// Per liquid, the volume of the 2h nodes inside it twice (or more) that reach a corner of the
// cells remeshed through such nodes: what the remeshing merged (not in refused or skipped regions).
std::map<MaterialId, double> merged_twice(const Srg& grid, const Voxelization& vox, const std::vector<Ijk>& region) {
  const double cell = grid.spacing(Srg::kMeshLevel), node_volume = cell * cell * cell;
  std::set<Ijk> seen;
  std::vector<Ijk> todo;
  for (const Ijk& c : region) {
    for (int k = 0; k < 8; ++k) {
      const Ijk p = cell_corner(c, k);
      if (counted_twice(grid, vox, p) && seen.insert(p).second) todo.push_back(p);
    }
  }
  std::map<MaterialId, double> twice;
  while (!todo.empty()) {
    const Ijk p = todo.back();
    todo.pop_back();
    const NodeState& s = *counted_twice(grid, vox, p);
    twice[s.material] += (s.counter - 1) * node_volume;
    for (int a = 0; a < 6; ++a) {
      Ijk q = p;
      q[a / 2] += a % 2 ? 1 : -1;
      if (counted_twice(grid, vox, q) && seen.insert(q).second) todo.push_back(q);
    }
  }
  return twice;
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
      const auto s = ray_triangle(o, d, p[u.v[0]], p[u.v[1]], p[u.v[2]], nearest);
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

std::vector<RemovedPiece> erased_droplets(const RemeshStats& erased, const std::vector<Ijk>& remeshed, const Srg& grid,
                                          const Voxelization& vox, const std::map<MaterialId, double>& volumes,
                                          double limit) {
  const double cell = grid.spacing(Srg::kMeshLevel);
  std::map<MaterialId, double> twice = merged_twice(grid, vox, remeshed);
  // The vertices lost by each liquid, and those of them away from what was counted twice.
  const MarkedCells lattice(grid.origin(), cell);
  std::map<MaterialId, int> lost, apart;
  RemeshStats over;
  for (const auto& [m, x] : erased.erased) {
    ++lost[m];
    if (overlapped_there(grid, vox, lattice, m, x)) continue;
    ++apart[m];
    over.erased.emplace_back(m, x);
  }
  for (const auto& [m, dv] : erased.volume_change) {
    const auto v = volumes.find(m);
    if (m < kFirstLiquid || v == volumes.end() || !apart.count(m)) continue;
    const double shed = (-dv - twice[m]) * apart.at(m) / lost.at(m);
    if (shed > limit * v->second) over.volume_change[m] = -shed;
  }
  std::erase_if(over.erased, [&](const auto& e) { return !over.volume_change.count(e.first); });
  return rupture_droplets(over, lattice);
}

}  // namespace meniscus::tracker
