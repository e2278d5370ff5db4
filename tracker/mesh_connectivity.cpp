// Incidence lists with a journal, fans, boundary half-edges and loops, components, and the
// local closed-manifold check (DESIGN.md "connectivity of S").
#include "tracker/mesh_connectivity.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_set>

#include "base/check.hpp"
#include "base/edge_key.hpp"
#include "base/union_find.hpp"

namespace meniscus::tracker {

MeshConnectivity::MeshConnectivity(int vertex_count, std::span<const std::array<int, 3>> triangles)
    : triangles_(triangles.begin(), triangles.end()), alive_(triangles.size(), 1), incident_(vertex_count) {
  for (int t = 0; t < triangle_slots(); ++t) link(t);
}

MeshConnectivity::MeshConnectivity(const SurfaceMesh& mesh)
    : alive_(mesh.triangle_count(), 1), incident_(mesh.vertex_count()) {
  triangles_.reserve(mesh.triangle_count());
  for (const Triangle& t : mesh.triangles()) triangles_.push_back(t.v);
  for (int t = 0; t < triangle_slots(); ++t) link(t);
}

void MeshConnectivity::link(int t) {
  for (int v : triangles_[t]) incident_[v].push_back(t);
}

void MeshConnectivity::unlink(int t) {
  for (int v : triangles_[t]) std::erase(incident_[v], t);
}

bool MeshConnectivity::contains(int t, int v) const {
  const auto& c = triangles_[t];
  return c[0] == v || c[1] == v || c[2] == v;
}

bool MeshConnectivity::runs(int t, int a, int b) const {
  const auto& c = triangles_[t];
  for (int i = 0; i < 3; ++i) {
    if (c[i] == a && c[(i + 1) % 3] == b) return true;
  }
  return false;
}

int MeshConnectivity::opposite(int t, int a, int b) const {
  for (int v : triangles_[t]) {
    if (v != a && v != b) return v;
  }
  return -1;
}

EdgeTriangles MeshConnectivity::edge(int a, int b) const {
  EdgeTriangles e;
  for (int t : incident_[a]) {
    if (!contains(t, b)) continue;
    ++e.count;
    (runs(t, a, b) ? e.forward : e.backward) = t;
  }
  return e;
}

std::vector<int> MeshConnectivity::one_ring(int v) const {
  std::vector<int> n;
  for (int t : incident_[v]) {
    for (int w : triangles_[t]) {
      if (w != v) n.push_back(w);
    }
  }
  std::sort(n.begin(), n.end());
  n.erase(std::unique(n.begin(), n.end()), n.end());
  return n;
}

std::vector<std::vector<int>> MeshConnectivity::fans(int v) const {
  const std::vector<int>& inc = incident_[v];
  std::vector<int> fan(inc.size(), -1);
  std::vector<std::vector<int>> out;
  std::vector<size_t> stack;
  // Two triangles at v are in one fan when they share a vertex other than v: an edge at v.
  auto share_edge = [&](int s, int r) {
    for (int x : triangles_[s]) {
      if (x != v && contains(r, x)) return true;
    }
    return false;
  };
  for (size_t s = 0; s < inc.size(); ++s) {
    if (fan[s] >= 0) continue;
    const int f = static_cast<int>(out.size());
    fan[s] = f;
    stack.assign(1, s);
    while (!stack.empty()) {
      const size_t q = stack.back();
      stack.pop_back();
      for (size_t r = 0; r < inc.size(); ++r) {
        if (fan[r] < 0 && share_edge(inc[q], inc[r])) fan[r] = f, stack.push_back(r);
      }
    }
    out.emplace_back();
  }
  for (size_t s = 0; s < inc.size(); ++s) out[fan[s]].push_back(inc[s]);
  return out;
}

int MeshConnectivity::add_vertex() {
  incident_.emplace_back();
  if (journal_open_) journal_.push_back({Edit::kAddVertex, vertex_count() - 1, {}});
  return vertex_count() - 1;
}

int MeshConnectivity::add_triangle(const std::array<int, 3>& v) {
  for (int w : v) MENISCUS_DCHECK(w >= 0 && w < vertex_count(), "triangle corner out of range");
  triangles_.push_back(v);
  alive_.push_back(1);
  const int t = triangle_slots() - 1;
  link(t);
  if (journal_open_) journal_.push_back({Edit::kAddTriangle, t, {}});
  return t;
}

void MeshConnectivity::remove_triangle(int t) {
  MENISCUS_DCHECK(alive(t), "removing a dead triangle");
  unlink(t);
  alive_[t] = 0;
  if (journal_open_) journal_.push_back({Edit::kRemoveTriangle, t, triangles_[t]});
}

void MeshConnectivity::set_triangle(int t, const std::array<int, 3>& v) {
  MENISCUS_DCHECK(alive(t), "changing a dead triangle");
  if (journal_open_) journal_.push_back({Edit::kSetTriangle, t, triangles_[t]});
  // Only the corners that change move between incidence lists, so the others keep their order.
  const std::array<int, 3> old = triangles_[t];
  for (int w : old) {
    if (std::find(v.begin(), v.end(), w) == v.end()) std::erase(incident_[w], t);
  }
  triangles_[t] = v;
  for (int w : v) {
    if (std::find(old.begin(), old.end(), w) == old.end()) incident_[w].push_back(t);
  }
}

void MeshConnectivity::begin_patch() {
  MENISCUS_CHECK(!journal_open_, "a patch is open already");
  journal_.clear();
  journal_open_ = true;
}

void MeshConnectivity::commit_patch() {
  journal_.clear();
  journal_open_ = false;
}

void MeshConnectivity::rollback_patch() {
  journal_open_ = false;
  for (auto it = journal_.rbegin(); it != journal_.rend(); ++it) {
    switch (it->kind) {
      case Edit::kAddVertex:
        incident_.pop_back();
        break;
      case Edit::kAddTriangle:
        unlink(it->t);
        triangles_.pop_back();
        alive_.pop_back();
        break;
      case Edit::kRemoveTriangle:
        alive_[it->t] = 1;
        link(it->t);
        break;
      case Edit::kSetTriangle:
        set_triangle(it->t, it->old);
        break;
    }
  }
  journal_.clear();
}

std::vector<BoundaryHalfEdge> boundary_half_edges(std::span<const Triangle> tris, std::span<const int> candidates,
                                                  std::span<const int> against) {
  std::unordered_set<std::uint64_t> runs;
  runs.reserve(3 * against.size());
  for (int t : against) {
    for (int k = 0; k < 3; ++k) runs.insert(directed_edge_key(tris[t].v[k], tris[t].v[(k + 1) % 3]));
  }
  std::vector<BoundaryHalfEdge> out;
  for (int t : candidates) {
    for (int k = 0; k < 3; ++k) {
      const int a = tris[t].v[k], b = tris[t].v[(k + 1) % 3];
      if (!runs.count(directed_edge_key(b, a))) out.push_back({a, b, t});
    }
  }
  return out;
}

std::vector<std::vector<int>> boundary_loops(const SurfaceMesh& mesh) {
  std::vector<int> all(mesh.triangle_count());
  for (int t = 0; t < mesh.triangle_count(); ++t) all[t] = t;
  std::map<int, std::vector<int>> leaving;  // boundary half-edge a -> b, listed at a
  for (const BoundaryHalfEdge& h : boundary_half_edges(mesh.triangles(), all, all)) leaving[h.from].push_back(h.to);
  std::vector<std::vector<int>> loops;
  for (auto& [start, list] : leaving) {
    while (!list.empty()) {
      std::vector<int> loop = {start};
      bool closed = false;
      for (int cur = start;;) {
        auto& l = leaving[cur];
        if (l.empty()) break;
        const int next = l.back();
        l.pop_back();
        if (next == start) {
          closed = true;
          break;
        }
        loop.push_back(next);
        cur = next;
      }
      if (closed && loop.size() >= 3) loops.push_back(std::move(loop));
    }
  }
  return loops;
}

std::vector<int> vertex_components(const SurfaceMesh& mesh) {
  UnionFind sets(mesh.vertex_count());
  for (const Triangle& t : mesh.triangles()) {
    sets.unite(t.v[0], t.v[1]);
    sets.unite(t.v[1], t.v[2]);
  }
  return sets.roots();
}

std::vector<int> triangle_components(const MeshConnectivity& conn) {
  UnionFind sets(conn.triangle_slots());
  for (int v = 0; v < conn.vertex_count(); ++v) {
    const auto& inc = conn.triangles_at(v);
    for (size_t i = 0; i < inc.size(); ++i) {
      for (size_t j = i + 1; j < inc.size(); ++j) {
        // Joined across an edge at v: they share a corner other than v.
        for (int x : conn.triangle(inc[i])) {
          if (x != v && conn.contains(inc[j], x)) {
            sets.unite(inc[i], inc[j]);
            break;
          }
        }
      }
    }
  }
  std::vector<int> label(conn.triangle_slots(), -1), of_root(conn.triangle_slots(), -1);
  int next = 0;
  for (int t = 0; t < conn.triangle_slots(); ++t) {
    if (!conn.alive(t)) continue;
    int& r = of_root[sets.find(t)];
    if (r < 0) r = next++;
    label[t] = r;
  }
  return label;
}

std::string ManifoldDefects::first() const {
  if (degenerate_triangles) return "a degenerate triangle";
  if (boundary_edges) return "a boundary edge";
  if (nonmanifold_edges) return "a non-manifold edge";
  if (misoriented_edges) return "an inconsistently oriented edge";
  if (nonmanifold_vertices) return "a non-manifold vertex";
  return "";
}

namespace {

// The link of v (per triangle the edge opposite v, oriented) is exactly one cycle.
bool one_closed_fan(const MeshConnectivity& conn, int v, std::vector<std::pair<int, int>>& link) {
  link.clear();
  for (int t : conn.triangles_at(v)) {
    const auto& c = conn.triangle(t);
    const int k = c[0] == v ? 0 : (c[1] == v ? 1 : 2);
    link.push_back({c[(k + 1) % 3], c[(k + 2) % 3]});
  }
  if (link.empty()) return true;
  std::sort(link.begin(), link.end());
  size_t visited = 1;
  const int start = link[0].first;
  for (int cur = link[0].second; cur != start && visited <= link.size(); ++visited) {
    auto it = std::lower_bound(link.begin(), link.end(), std::make_pair(cur, -1));
    if (it == link.end() || it->first != cur) return false;
    cur = it->second;
  }
  return visited == link.size();
}

}  // namespace

ManifoldDefects validate_around(const MeshConnectivity& conn, std::span<const Vec3> positions,
                                std::span<const int> vertices) {
  std::vector<int> checked(vertices.begin(), vertices.end());
  std::sort(checked.begin(), checked.end());
  checked.erase(std::unique(checked.begin(), checked.end()), checked.end());
  auto is_checked = [&](int v) { return std::binary_search(checked.begin(), checked.end(), v); };
  ManifoldDefects d;
  std::vector<std::pair<int, int>> link;
  for (int v : checked) {
    for (int t : conn.triangles_at(v)) {
      // Each triangle once: at its smallest checked corner.
      const auto& c = conn.triangle(t);
      bool first = true;
      for (int w : c) first &= w >= v || !is_checked(w);
      if (!first) continue;
      const double area2 = (positions[c[1]] - positions[c[0]]).cross(positions[c[2]] - positions[c[0]]).norm();
      if (!std::isfinite(area2) || area2 == 0.0) ++d.degenerate_triangles;
    }
    for (int w : conn.one_ring(v)) {
      if (w < v && is_checked(w)) continue;  // each edge once
      const EdgeTriangles e = conn.edge(v, w);
      if (e.count == 1) ++d.boundary_edges;
      if (e.count > 2) ++d.nonmanifold_edges;
      if (e.count == 2 && (e.forward < 0 || e.backward < 0)) ++d.misoriented_edges;
    }
    if (!one_closed_fan(conn, v, link)) ++d.nonmanifold_vertices;
  }
  return d;
}

}  // namespace meniscus::tracker
