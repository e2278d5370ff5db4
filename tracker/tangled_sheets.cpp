// Tangled-sheet detection: per vertex, the hits of two short rays along its normal; seeds by
// their crossings, then a breadth-first spread over one-rings.
#include "tracker/tangled_sheets.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "tracker/point_triangle.hpp"
#include "tracker/triangle_grid.hpp"

namespace meniscus::tracker {
namespace {

struct VertexRays {
  double medial = std::numeric_limits<double>::infinity();  ///< D: half the chord to the far side
  bool seed = false;
};

// Area-weighted outward normals of the vertices' own material.
std::vector<Vec3> vertex_normals(const SurfaceMesh& mesh) {
  const auto& p = mesh.positions();
  std::vector<Vec3> n(p.size(), Vec3::Zero());
  for (const Triangle& t : mesh.triangles()) {
    const Vec3 a = (p[t.v[1]] - p[t.v[0]]).cross(p[t.v[2]] - p[t.v[0]]);
    for (int v : t.v) n[v] += a;
  }
  for (Vec3& v : n) {
    if (v.squaredNorm() > 0) v.normalize();
  }
  return n;
}

// The two rays from vertex i: D from the nearest triangle of its own material that the inward
// ray leaves through; the crossings merge hits closer than `merge` (a twin pair is one
// interface) and skip those at the vertex itself (its own interface).
VertexRays shoot(const SurfaceMesh& mesh, const TriangleGrid& bins, const std::vector<Vec3>& normals, int i, double h,
                 const TangledSheetOptions& options) {
  const auto& p = mesh.positions();
  const auto& tris = mesh.triangles();
  const MaterialId own = mesh.vertex_materials()[i];
  const double reach = options.reach * h, merge = 0.05 * h;
  VertexRays out;
  if (normals[i].squaredNorm() == 0) return out;
  struct Hit {
    double s;  // signed: along the normal positive, against it negative
    MaterialId material;
  };
  std::vector<Hit> hits;
  // Against the normal first: D decides whether the vertex can be one at all.
  for (const double sign : {-1.0, 1.0}) {
    const Vec3 d = sign * normals[i];
    for (int j : bins.along(p[i], p[i] + reach * d)) {
      const Triangle& u = tris[j];
      if (std::find(u.v.begin(), u.v.end(), i) != u.v.end()) continue;
      const auto s = ray_triangle(p[i], d, p[u.v[0]], p[u.v[1]], p[u.v[2]], reach);
      if (!s || *s < merge) continue;
      hits.push_back({sign * *s, u.material});
      if (sign < 0 && u.material == own) {
        const Vec3 m = (p[u.v[1]] - p[u.v[0]]).cross(p[u.v[2]] - p[u.v[0]]);
        if (m.dot(d) > 0) out.medial = std::min(out.medial, 0.5 * *s);  // leaves its liquid there
      }
    }
    if (!(out.medial < options.medial * h)) return out;
  }
  std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.s < b.s; });
  int crossings = 0;
  bool two_materials = false;
  for (size_t k = 0; k < hits.size(); ++k) {
    if (k == 0 || hits[k].s - hits[k - 1].s > merge) ++crossings;
    two_materials = two_materials || hits[k].material != hits[0].material;
  }
  out.seed = crossings >= options.crossings && two_materials;
  return out;
}

}  // namespace

std::vector<std::vector<int>> tangled_sheets(const SurfaceMesh& mesh, double h, const TangledSheetOptions& options,
                                             const std::vector<char>* among) {
  const int n = mesh.vertex_count();
  std::vector<std::vector<int>> sheets;
  if (n == 0) return sheets;
  const std::vector<std::array<int, 3>> corners = triangle_corners(mesh);
  const TriangleGrid bins(mesh.positions(), corners, 2 * h);
  const std::vector<Vec3> normals = vertex_normals(mesh);
  std::vector<VertexRays> rays(n);
  tbb::parallel_for(0, n, [&](int i) {
    if (!among || (*among)[i]) rays[i] = shoot(mesh, bins, normals, i, h, options);
  });
  if (std::none_of(rays.begin(), rays.end(), [](const VertexRays& r) { return r.seed; })) return sheets;

  // Vertex -> triangles in CSR form, for the one-rings (lighter than MeshConnectivity's lists).
  const auto& tris = mesh.triangles();
  std::vector<int> start(n + 1, 0), at(3 * tris.size());
  for (const Triangle& t : tris) {
    for (int v : t.v) ++start[v + 1];
  }
  for (int v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int t = 0; t < static_cast<int>(tris.size()); ++t) {
    for (int v : tris[t].v) at[fill[v]++] = t;
  }
  std::vector<char> taken(n, 0);
  for (int s = 0; s < n; ++s) {
    if (!rays[s].seed || taken[s]) continue;
    std::vector<int> sheet{s};
    std::deque<int> queue{s};
    taken[s] = 1;
    while (!queue.empty() && static_cast<int>(sheet.size()) < options.max_vertices) {
      const int v = queue.front();
      queue.pop_front();
      for (int k = start[v]; k < start[v + 1]; ++k) {
        for (const int w : tris[at[k]].v) {
          if (taken[w] || !(rays[w].medial < options.medial * h)) continue;
          if (static_cast<int>(sheet.size()) >= options.max_vertices) break;
          taken[w] = 1;
          sheet.push_back(w);
          queue.push_back(w);
        }
      }
    }
    std::sort(sheet.begin(), sheet.end());
    sheets.push_back(std::move(sheet));
  }
  return sheets;
}

std::vector<Ijk> sheet_cells(const SurfaceMesh& mesh, const std::vector<std::vector<int>>& sheets,
                             const MarkedCells& lattice) {
  std::vector<Ijk> cells;
  for (const auto& sheet : sheets) {
    for (int v : sheet) cells.push_back(lattice.cell_of(mesh.positions()[v]));
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

}  // namespace meniscus::tracker
