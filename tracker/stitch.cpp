// Splicing S's boundary polylines into the new polygons; fans from centroids; hole filling.
#include "tracker/stitch.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "tracker/mesh_connectivity.hpp"

namespace meniscus::tracker {
namespace {

constexpr double kOnPlane = 1e-7;  // in cell units; cut vertices sit exactly on their planes

bool near_plane(const MarkedCells& cells, int axis, double x, int* index) {
  const double q = cells.coordinate(axis, x);
  const double r = std::round(q);
  if (std::abs(q - r) > kOnPlane) return false;
  if (index) *index = static_cast<int>(r);
  return true;
}

// Whether p lies on face f (2 axis + side) of cell c.
bool on_face(const MarkedCells& cells, const Ijk& c, int f, const Vec3& p) {
  const int a = f / 2, side = f % 2;
  int idx;
  if (!near_plane(cells, a, p[a], &idx) || idx != c[a] + side) return false;
  for (int b = 0; b < 3; ++b) {
    if (b == a) continue;
    const double q = cells.coordinate(b, p[b]) - c[b];
    if (q < -kOnPlane || q > 1 + kOnPlane) return false;
  }
  return true;
}

Ijk across(const Ijk& c, int f) {
  Ijk n = c;
  n[f / 2] += f % 2 ? 1 : -1;
  return n;
}

// Fan from a new vertex at the polygon's centroid (the polygon may be far from convex after
// splicing, but it stays within one cell and its centroid off the face planes it touches).
void centroid_fan(SurfaceMesh& mesh, const std::vector<int>& poly, MaterialId m) {
  if (poly.size() == 3) {
    mesh.add_triangle(poly[0], poly[1], poly[2], m);
    return;
  }
  Vec3 c = Vec3::Zero();
  for (int v : poly) c += mesh.positions()[v];
  const int centre = mesh.add_vertex(c / static_cast<double>(poly.size()), m);
  for (size_t i = 0; i < poly.size(); ++i) mesh.add_triangle(poly[i], poly[(i + 1) % poly.size()], centre, m);
}

}  // namespace

OpenBoundary::OpenBoundary(const SurfaceMesh& clipped, const std::vector<int>& near, const std::vector<int>& cut,
                           const MarkedCells& cells) {
  for (const BoundaryHalfEdge& h : boundary_half_edges(clipped.triangles(), cut, near)) {
    half_edges_.push_back({h.from, h.to, h.triangle});
  }
  on_line_.assign(clipped.vertex_count(), 0);
  for (size_t i = 0; i < half_edges_.size(); ++i) leaving_[half_edges_[i].from].push_back(static_cast<int>(i));
  // Sorted so that the map's content, not its iteration order, decides everything below.
  std::vector<int> verts;
  for (const auto& [v, list] : leaving_) verts.push_back(v);
  std::sort(verts.begin(), verts.end());
  for (int v : verts) {
    const Vec3& p = clipped.positions()[v];
    std::array<int, 3> idx{};
    int fixed = 0, free_axis = -1;
    for (int a = 0; a < 3; ++a) {
      if (near_plane(cells, a, p[a], &idx[a])) {
        ++fixed;
      } else {
        free_axis = a;
      }
    }
    if (fixed < 2) continue;
    on_line_[v] = 1;
    const MaterialId m = clipped.vertex_materials()[v];
    auto put = [&](const Ijk& lower, int axis, int vertex) {
      auto [it, inserted] = on_edge_.try_emplace(MarkedCells::edge_id(lower, axis) * 64 + m, vertex);
      if (!inserted && it->second != vertex) it->second = -2;
    };
    if (fixed == 2) {
      Ijk lower = {idx[0], idx[1], idx[2]};
      lower[free_axis] = static_cast<int>(std::floor(cells.coordinate(free_axis, p[free_axis])));
      put(lower, free_axis, v);
    } else {
      // On a lattice node: every edge there would see it; none may use it.
      for (int a = 0; a < 3; ++a) {
        Ijk lower = {idx[0], idx[1], idx[2]};
        put(lower, a, -2);
        --lower[a];
        put(lower, a, -2);
      }
    }
  }
}

int OpenBoundary::vertex_on_edge(std::uint64_t edge_id, MaterialId m) const {
  auto it = on_edge_.find(edge_id * 64 + m);
  return it == on_edge_.end() ? -1 : it->second;
}

bool OpenBoundary::on_lattice_line(int v) const { return v < static_cast<int>(on_line_.size()) && on_line_[v]; }

const std::vector<int>& OpenBoundary::leaving(int v) const {
  static const std::vector<int> none;
  auto it = leaving_.find(v);
  return it == leaving_.end() ? none : it->second;
}

StitchResult stitch(SurfaceMesh& mesh, const OpenBoundary& boundary, const std::vector<PatchPolygon>& polygons,
                    const MarkedCells& cells, bool fill_holes) {
  StitchResult out;
  std::set<Ijk> grow;
  std::vector<char> used(boundary.half_edges().size(), 0);
  std::vector<int> poly, path;
  for (const PatchPolygon& pg : polygons) {
    poly.clear();
    const int n = static_cast<int>(pg.vertices.size());
    for (int i = 0; i < n; ++i) {
      const int a = pg.vertices[i], b = pg.vertices[(i + 1) % n];
      poly.push_back(a);
      if (pg.faces[i] < 0) continue;
      // S's boundary runs the other way: from b to a, within the face.
      const Ijk& cell = pg.cells[i];
      const int f = pg.faces[i];
      path.clear();
      bool ok = false;
      std::vector<int> taken;
      for (int cur = b, steps = 0; steps < 100000; ++steps) {
        int pick = -1, count = 0;
        for (int h : boundary.leaving(cur)) {
          const auto& he = boundary.half_edges()[h];
          if (used[h] || !on_face(cells, cell, f, mesh.positions()[he.to])) continue;
          if (he.to == a) {
            pick = h;
            count = 1;
            break;
          }
          pick = h;
          ++count;
        }
        if (count != 1) break;
        taken.push_back(pick);
        used[pick] = 1;
        const int to = boundary.half_edges()[pick].to;
        if (to == a) {
          ok = true;
          break;
        }
        if (boundary.on_lattice_line(to)) break;  // reached another stencil point
        path.push_back(to);
        cur = to;
      }
      if (!ok) {
        for (int h : taken) used[h] = 0;
        ++out.unmatched;
        grow.insert(across(cell, f));
        continue;
      }
      poly.insert(poly.end(), path.rbegin(), path.rend());
    }
    centroid_fan(mesh, poly, pg.material);
  }
  for (size_t h = 0; h < used.size(); ++h) {
    if (used[h]) continue;
    ++out.unmatched;
    const auto& t = mesh.triangles()[boundary.half_edges()[h].triangle];
    const Vec3 c = (mesh.positions()[t.v[0]] + mesh.positions()[t.v[1]] + mesh.positions()[t.v[2]]) / 3.0;
    grow.insert(cells.cell_of(c));
  }
  out.grow.assign(grow.begin(), grow.end());
  if (fill_holes && out.unmatched > 0) out.holes_filled = fill_mesh_holes(mesh);
  return out;
}

int fill_mesh_holes(SurfaceMesh& mesh, const std::vector<char>* keep_open) {
  int holes = 0;
  for (std::vector<int>& loop : boundary_loops(mesh)) {
    if (keep_open && std::any_of(loop.begin(), loop.end(), [&](int v) {
          return v < static_cast<int>(keep_open->size()) && (*keep_open)[v];
        })) {
      continue;
    }
    // The hole's boundary runs a -> b in the mesh; the filling needs b -> a.
    const MaterialId m = mesh.vertex_materials()[loop[0]];
    std::reverse(loop.begin(), loop.end());
    centroid_fan(mesh, loop, m);
    ++holes;
  }
  return holes;
}

}  // namespace meniscus::tracker
