// Validation of the multi-material mesh: per material, edge incidence (closed, manifold,
// oriented), vertex fans (vertex-manifold), component volumes by union-find (Eq. 1).
#include "tracker/mesh_validate.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace meniscus::tracker {
namespace {

struct DirectedEdge {
  int a, b, tri;
  bool operator<(const DirectedEdge& o) const {
    return std::tie(a, b, tri) < std::tie(o.a, o.b, o.tri);
  }
};

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

MaterialReport check_material(const MaterialMesh& m) {
  MaterialReport r;
  r.material = m.material;
  r.triangles = static_cast<int>(m.triangles.size());
  r.volume = enclosed_volume(m.positions, m.triangles);
  const int nt = r.triangles;

  for (const auto& t : m.triangles) {
    const Vec3 &p0 = m.positions[t[0]], &p1 = m.positions[t[1]], &p2 = m.positions[t[2]];
    const double area2 = (p1 - p0).cross(p2 - p0).norm();
    if (!std::isfinite(area2) || area2 == 0.0) ++r.degenerate_triangles;
  }

  // Edge incidence, keyed by the undirected edge (min, max), sorted for a deterministic pass.
  std::vector<DirectedEdge> edges;
  edges.reserve(3 * nt);
  for (int i = 0; i < nt; ++i) {
    for (int k = 0; k < 3; ++k) {
      int a = m.triangles[i][k], b = m.triangles[i][(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), a < b ? i : ~i});
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<int> parent(nt);
  std::iota(parent.begin(), parent.end(), 0);
  auto tri_of = [](const DirectedEdge& d) { return d.tri >= 0 ? d.tri : ~d.tri; };
  for (auto first = edges.begin(); first != edges.end();) {
    auto last = first;
    while (last != edges.end() && last->a == first->a && last->b == first->b) ++last;
    const auto n = last - first;
    if (n == 1) ++r.boundary_edges;
    if (n > 2) ++r.nonmanifold_edges;
    if (n == 2 && ((first->tri >= 0) == ((first + 1)->tri >= 0))) ++r.misoriented_edges;
    for (auto it = first + 1; it < last; ++it) {
      parent[find_root(parent, tri_of(*first))] = find_root(parent, tri_of(*it));
    }
    first = last;
  }

  // Vertex fans: around vertex v each incident triangle contributes the link edge
  // (next, prev); the vertex is manifold when these edges form exactly one cycle.
  std::vector<std::vector<std::pair<int, int>>> link(m.positions.size());
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) link[t[k]].push_back({t[(k + 1) % 3], t[(k + 2) % 3]});
  }
  for (auto& l : link) {
    if (l.empty()) continue;
    std::sort(l.begin(), l.end());
    // Walk from the first link edge, following next -> prev; count how many are visited.
    size_t visited = 1;
    int start = l[0].first, cur = l[0].second;
    bool broken = false;
    while (cur != start && visited <= l.size()) {
      auto it = std::lower_bound(l.begin(), l.end(), std::make_pair(cur, -1));
      if (it == l.end() || it->first != cur) {
        broken = true;
        break;
      }
      cur = it->second;
      ++visited;
    }
    if (broken || visited != l.size()) ++r.nonmanifold_vertices;
  }

  // Component volumes, components numbered by their first triangle.
  std::vector<int> comp_of_root(nt, -1);
  std::vector<std::vector<std::array<int, 3>>> comps;
  for (int i = 0; i < nt; ++i) {
    int root = find_root(parent, i);
    if (comp_of_root[root] < 0) {
      comp_of_root[root] = static_cast<int>(comps.size());
      comps.emplace_back();
    }
    comps[comp_of_root[root]].push_back(m.triangles[i]);
  }
  for (const auto& c : comps) r.component_volumes.push_back(enclosed_volume(m.positions, c));
  return r;
}

}  // namespace

bool MeshReport::ok() const { return first_defect().empty(); }

const MaterialReport* MeshReport::find(MaterialId m) const {
  for (const auto& r : materials) {
    if (r.material == m) return &r;
  }
  return nullptr;
}

std::string MeshReport::first_defect() const {
  std::ostringstream s;
  if (mixed_triangles > 0) {
    s << mixed_triangles << " triangles reference vertices of another material";
    return s.str();
  }
  for (const auto& r : materials) {
    auto say = [&](int n, const char* what) {
      s << "material " << r.material << ": " << n << " " << what;
      return s.str();
    };
    if (r.degenerate_triangles) return say(r.degenerate_triangles, "degenerate or non-finite triangles");
    if (r.boundary_edges) return say(r.boundary_edges, "boundary edges (mesh not closed)");
    if (r.nonmanifold_edges) return say(r.nonmanifold_edges, "non-manifold edges");
    if (r.misoriented_edges) return say(r.misoriented_edges, "inconsistently oriented edges");
    if (r.nonmanifold_vertices) return say(r.nonmanifold_vertices, "non-manifold vertices");
    if (!(r.volume > 0.0)) {
      s << "material " << r.material << ": enclosed volume " << r.volume << " is not positive";
      return s.str();
    }
  }
  return {};
}

MeshReport validate(const SurfaceMesh& mesh) {
  MeshReport report;
  for (const Triangle& t : mesh.triangles()) {
    for (int v : t.v) {
      if (mesh.vertex_materials()[v] != t.material) {
        ++report.mixed_triangles;
        break;
      }
    }
  }
  for (MaterialId m : mesh.materials()) report.materials.push_back(check_material(mesh.material_mesh(m)));
  return report;
}

}  // namespace meniscus::tracker

