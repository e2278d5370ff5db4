// Local edge operations on S with vertex -> triangle lists; twins (coincident vertices of two
// materials) are found once by exact position and kept in step by mirrored operations.
#include "tracker/mesh_quality.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "tracker/mesh_connectivity.hpp"

namespace meniscus::tracker {
namespace {

constexpr int kNoTwin = -1, kLocked = -2;

struct Work {
  std::vector<Vec3> pos;
  std::vector<MaterialId> vmat;
  std::vector<std::array<int, 3>> tri;
  std::vector<MaterialId> tmat;
  std::vector<char> tri_dead, vert_dead;
  std::vector<std::vector<int>> vt;  // vertex -> alive incident triangles
  std::vector<int> twin;
  MeshQualityOptions o;
  double cos_feature = 0;
  MeshQualityStats stats;

  explicit Work(const SurfaceMesh& m, const MeshQualityOptions& options) : o(options) {
    pos = m.positions();
    vmat = m.vertex_materials();
    for (const Triangle& t : m.triangles()) tri.push_back(t.v), tmat.push_back(t.material);
    tri_dead.assign(tri.size(), 0);
    vert_dead.assign(pos.size(), 0);
    vt.assign(pos.size(), {});
    for (int t = 0; t < static_cast<int>(tri.size()); ++t) {
      for (int v : tri[t]) vt[v].push_back(t);
    }
    cos_feature = std::cos(o.feature_angle * 3.14159265358979 / 180.0);
    // Twins by exact position; three or more coincident vertices (a triple line) are locked.
    std::map<std::tuple<double, double, double>, std::vector<int>> at;
    for (int v = 0; v < static_cast<int>(pos.size()); ++v) at[{pos[v].x(), pos[v].y(), pos[v].z()}].push_back(v);
    twin.assign(pos.size(), kNoTwin);
    for (const auto& [key, vs] : at) {
      if (vs.size() == 2 && vmat[vs[0]] != vmat[vs[1]]) {
        twin[vs[0]] = vs[1], twin[vs[1]] = vs[0];
      } else if (vs.size() >= 2) {
        for (int v : vs) twin[v] = kLocked;
      }
    }
  }

  Vec3 normal(int t) const {  // area-weighted (twice the area)
    const auto& v = tri[t];
    return (pos[v[1]] - pos[v[0]]).cross(pos[v[2]] - pos[v[0]]);
  }
  static double volume_of(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)) / 6.0; }
  double volume(int t) const { return volume_of(pos[tri[t][0]], pos[tri[t][1]], pos[tri[t][2]]); }
  bool contains(int t, int v) const { return tri[t][0] == v || tri[t][1] == v || tri[t][2] == v; }
  int opposite(int t, int a, int b) const {
    for (int v : tri[t]) {
      if (v != a && v != b) return v;
    }
    return -1;
  }
  bool directed(int t, int a, int b) const {  // does t run a -> b?
    for (int i = 0; i < 3; ++i) {
      if (tri[t][i] == a && tri[t][(i + 1) % 3] == b) return true;
    }
    return false;
  }
  // The two triangles of edge (a, b): first the one running a -> b. False if not a manifold edge.
  bool edge(int a, int b, int& t1, int& t2) const {
    t1 = t2 = -1;
    int count = 0;
    for (int t : vt[a]) {
      if (!contains(t, b)) continue;
      ++count;
      (directed(t, a, b) ? t1 : t2) = t;
    }
    return count == 2 && t1 >= 0 && t2 >= 0;
  }
  std::vector<int> neighbours(int v) const {
    std::vector<int> n;
    for (int t : vt[v]) {
      for (int w : tri[t]) {
        if (w != v) n.push_back(w);
      }
    }
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    return n;
  }
  bool feature_edge(int a, int b) const {
    int t1, t2;
    if (!edge(a, b, t1, t2)) return true;
    const Vec3 n1 = normal(t1), n2 = normal(t2);
    return n1.dot(n2) < cos_feature * n1.norm() * n2.norm();
  }
  bool feature_vertex(int v) const {
    for (int w : neighbours(v)) {
      if (feature_edge(v, w)) return true;
    }
    return false;
  }
  void set_tri(int t, std::array<int, 3> v) { tri[t] = v; }
  int add_tri(std::array<int, 3> v, MaterialId m) {
    tri.push_back(v), tmat.push_back(m), tri_dead.push_back(0);
    const int t = static_cast<int>(tri.size()) - 1;
    for (int w : v) vt[w].push_back(t);
    return t;
  }
  void unlink(int v, int t) { std::erase(vt[v], t); }
  int add_vertex(const Vec3& p, MaterialId m) {
    pos.push_back(p), vmat.push_back(m), vert_dead.push_back(0), vt.emplace_back(), twin.push_back(kNoTwin);
    return static_cast<int>(pos.size()) - 1;
  }
  double h3() const { return o.h * o.h * o.h; }

  // --- split -------------------------------------------------------------------------------
  int split(int a, int b, const Vec3& p) {
    int t1, t2;
    edge(a, b, t1, t2);
    const int c = opposite(t1, a, b), d = opposite(t2, a, b);
    const int m = add_vertex(p, vmat[a]);
    const MaterialId mat = tmat[t1];
    unlink(b, t1), unlink(b, t2);
    set_tri(t1, {a, m, c});
    set_tri(t2, {b, m, d});
    vt[m].push_back(t1), vt[m].push_back(t2);
    vt[b].push_back(t2);
    add_tri({m, b, c}, mat);
    add_tri({m, a, d}, mat);
    unlink(a, t2);
    ++stats.splits;
    return m;
  }
  bool try_split(int a, int b) {
    int t1, t2;
    if (!edge(a, b, t1, t2)) return false;
    const int ta = twin[a], tb = twin[b];
    if (ta == kLocked || tb == kLocked) return ++stats.rejected, false;
    const Vec3 p = 0.5 * (pos[a] + pos[b]);
    if (ta >= 0 && tb >= 0) {
      int s1, s2;
      if (!edge(ta, tb, s1, s2)) return ++stats.rejected, false;
      const int m = split(a, b, p), m2 = split(ta, tb, p);
      twin[m] = m2, twin[m2] = m;
      return true;
    }
    split(a, b, p);
    return true;
  }

  // --- flip --------------------------------------------------------------------------------
  static double angle_at(const Vec3& apex, const Vec3& p, const Vec3& q) {
    const Vec3 u = p - apex, v = q - apex;
    return std::atan2(u.cross(v).norm(), u.dot(v));
  }
  // Whether flipping (a, b) is allowed and wanted, with its volume change.
  bool flip_ok(int a, int b, bool require_delaunay, int& c, int& d, double& dv) const {
    int t1, t2;
    if (!edge(a, b, t1, t2)) return false;
    c = opposite(t1, a, b), d = opposite(t2, a, b);
    // The Delaunay test first: most edges pass it, and it is the cheapest check.
    if (require_delaunay && angle_at(pos[c], pos[a], pos[b]) + angle_at(pos[d], pos[b], pos[a]) <= 3.14159265358979 + 1e-6) {
      return false;
    }
    if (c == d || vt[a].size() <= 3 || vt[b].size() <= 3) return false;
    for (int t : vt[c]) {
      if (contains(t, d)) return false;  // (c, d) exists already
    }
    const Vec3 n1 = normal(t1), n2 = normal(t2);
    if (n1.dot(n2) < cos_feature * n1.norm() * n2.norm()) return false;  // a feature
    const Vec3 m1 = (pos[d] - pos[a]).cross(pos[c] - pos[a]), m2 = (pos[b] - pos[d]).cross(pos[c] - pos[d]);
    const Vec3 avg = n1 + n2;
    if (m1.dot(avg) <= 0 || m2.dot(avg) <= 0) return false;  // would fold
    dv = volume_of(pos[a], pos[d], pos[c]) + volume_of(pos[d], pos[b], pos[c]) - volume(t1) - volume(t2);
    return std::abs(dv) <= o.max_volume_change * h3();
  }
  void flip(int a, int b) {
    int t1, t2;
    edge(a, b, t1, t2);
    const int c = opposite(t1, a, b), d = opposite(t2, a, b);
    set_tri(t1, {a, d, c});
    set_tri(t2, {d, b, c});
    unlink(a, t2), unlink(b, t1);
    vt[c].push_back(t2), vt[d].push_back(t1);
    ++stats.flips;
  }
  bool try_flip(int a, int b) {
    int c, d;
    double dv;
    if (!flip_ok(a, b, true, c, d, dv)) return false;
    const int ta = twin[a], tb = twin[b], tc = twin[c], td = twin[d];
    const bool any = ta != kNoTwin || tb != kNoTwin || tc != kNoTwin || td != kNoTwin;
    if (any) {
      if (ta < 0 || tb < 0 || tc < 0 || td < 0) return ++stats.rejected, false;
      int c2, d2;
      double dv2;
      if (!flip_ok(ta, tb, false, c2, d2, dv2) || std::minmax(c2, d2) != std::minmax(tc, td)) return ++stats.rejected, false;
      flip(a, b), flip(ta, tb);
      stats.volume_change += std::abs(dv) + std::abs(dv2);
      return true;
    }
    flip(a, b);
    stats.volume_change += std::abs(dv);
    return true;
  }

  // --- collapse ----------------------------------------------------------------------------
  // Whether collapsing b into a, with a moved to p, keeps the mesh manifold and well shaped.
  bool collapse_ok(int a, int b, const Vec3& p, double& dv) const {
    int t1, t2;
    if (!edge(a, b, t1, t2)) return false;
    const int c = opposite(t1, a, b), d = opposite(t2, a, b);
    const std::vector<int> na = neighbours(a), nb = neighbours(b);
    std::vector<int> common, all;
    std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
    std::set_union(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(all));
    if (common.size() != 2 || !std::binary_search(common.begin(), common.end(), c) ||
        !std::binary_search(common.begin(), common.end(), d)) {
      return false;  // the link condition
    }
    if (all.size() < 6) return false;  // all includes a and b: a tetrahedron would flatten
    const double max_len = o.max_edge * o.h;
    dv = -volume(t1) - volume(t2);
    for (int v : {a, b}) {
      for (int t : vt[v]) {
        if (t == t1 || t == t2) continue;
        std::array<int, 3> w = tri[t];
        std::array<Vec3, 3> q;
        for (int i = 0; i < 3; ++i) q[i] = w[i] == a || w[i] == b ? p : pos[w[i]];
        const Vec3 before = normal(t), after = (q[1] - q[0]).cross(q[2] - q[0]);
        if (after.dot(before) <= 0.2 * after.norm() * before.norm() || after.norm() < 1e-12 * o.h * o.h) return false;
        for (int i = 0; i < 3; ++i) {
          if ((q[i] - q[(i + 1) % 3]).norm() > max_len) return false;
        }
        dv += volume_of(q[0], q[1], q[2]) - volume(t);
      }
    }
    return std::abs(dv) <= o.max_volume_change * h3();
  }
  void collapse(int a, int b, const Vec3& p) {
    int t1, t2;
    edge(a, b, t1, t2);
    for (int t : {t1, t2}) {
      tri_dead[t] = 1;
      for (int v : tri[t]) unlink(v, t);
    }
    for (int t : vt[b]) {
      for (int& v : tri[t]) {
        if (v == b) v = a;
      }
      vt[a].push_back(t);
    }
    vt[b].clear();
    vert_dead[b] = 1;
    pos[a] = p;
    ++stats.collapses;
  }
  bool try_collapse(int a, int b) {
    int t1, t2;
    if (!edge(a, b, t1, t2)) return false;
    const int ta = twin[a], tb = twin[b];
    if (ta == kLocked || tb == kLocked) return ++stats.rejected, false;
    const bool fa = feature_vertex(a) || (ta >= 0 && tb < 0), fb = feature_vertex(b) || (tb >= 0 && ta < 0);
    if (fa && fb) return ++stats.rejected, false;
    // Keep a fixed vertex (feature, or the one end on a contact interface) where it is.
    int keep = a, gone = b;
    if (fb) std::swap(keep, gone);
    const Vec3 p = fa || fb ? pos[keep] : 0.5 * (pos[a] + pos[b]);
    double dv;
    if (!collapse_ok(keep, gone, p, dv)) return ++stats.rejected, false;
    if (ta >= 0 && tb >= 0) {
      double dv2;
      if (!collapse_ok(twin[keep], twin[gone], p, dv2)) return ++stats.rejected, false;
      const int k2 = twin[keep], g2 = twin[gone];
      collapse(keep, gone, p);
      collapse(k2, g2, p);
      stats.volume_change += std::abs(dv) + std::abs(dv2);
      return true;
    }
    collapse(keep, gone, p);
    stats.volume_change += std::abs(dv);
    return true;
  }

  // --- passes ------------------------------------------------------------------------------
  std::vector<std::pair<int, int>> edges() const {
    std::vector<std::pair<int, int>> e;
    for (int t = 0; t < static_cast<int>(tri.size()); ++t) {
      if (tri_dead[t]) continue;
      for (int i = 0; i < 3; ++i) {
        const int a = tri[t][i], b = tri[t][(i + 1) % 3];
        if (a < b) e.emplace_back(a, b);
      }
    }
    return e;
  }
  double length(const std::pair<int, int>& e) const { return (pos[e.first] - pos[e.second]).norm(); }

  void checkpoint() {
    if (o.after_operation) o.after_operation(result());
  }
  void split_pass() {
    if (!o.split) return;
    auto e = edges();
    const double lim = o.max_edge * o.h;
    std::erase_if(e, [&](const auto& x) { return length(x) <= lim; });
    std::stable_sort(e.begin(), e.end(), [&](const auto& x, const auto& y) { return length(x) > length(y); });
    for (const auto& [a, b] : e) {
      if (!vert_dead[a] && !vert_dead[b] && (pos[a] - pos[b]).norm() > lim && try_split(a, b)) checkpoint();
    }
  }
  void collapse_pass() {
    if (!o.collapse) return;
    auto e = edges();
    const double lim = o.min_edge * o.h;
    std::erase_if(e, [&](const auto& x) { return length(x) >= lim; });
    std::stable_sort(e.begin(), e.end(), [&](const auto& x, const auto& y) { return length(x) < length(y); });
    for (const auto& [a, b] : e) {
      if (!vert_dead[a] && !vert_dead[b] && (pos[a] - pos[b]).norm() < lim && try_collapse(a, b)) checkpoint();
    }
  }
  void flip_pass() {
    if (!o.flip) return;
    for (const auto& [a, b] : edges()) {
      if (!vert_dead[a] && !vert_dead[b] && try_flip(a, b)) checkpoint();
    }
  }
  void smooth_pass() {
    if (o.smoothing <= 0) return;
    const int n = static_cast<int>(pos.size());
    std::vector<Vec3> moved = pos;
    for (int v = 0; v < n; ++v) {
      if (vert_dead[v] || vt[v].empty() || twin[v] == kLocked || (twin[v] >= 0 && twin[v] < v)) continue;
      if (feature_vertex(v)) continue;
      Vec3 c = Vec3::Zero(), nrm = Vec3::Zero();
      const std::vector<int> ring = neighbours(v);
      for (int w : ring) c += pos[w];
      c /= static_cast<double>(ring.size());
      for (int t : vt[v]) nrm += normal(t);
      if (nrm.norm() == 0) continue;
      nrm.normalize();
      Vec3 d = o.smoothing * (c - pos[v]);
      d -= d.dot(nrm) * nrm;
      // No incident triangle may fold.
      bool ok = true;
      for (int t : vt[v]) {
        std::array<Vec3, 3> q;
        for (int i = 0; i < 3; ++i) q[i] = pos[tri[t][i]] + (tri[t][i] == v ? d : Vec3::Zero());
        if ((q[1] - q[0]).cross(q[2] - q[0]).dot(normal(t)) <= 0) ok = false;
      }
      if (!ok || d.norm() < 1e-9 * o.h) continue;
      moved[v] = pos[v] + d;
      if (twin[v] >= 0) moved[twin[v]] = moved[v];
      ++stats.smoothed;
    }
    pos = std::move(moved);
    checkpoint();
  }

  double total_volume() const {
    double v = 0;
    for (int t = 0; t < static_cast<int>(tri.size()); ++t) {
      if (!tri_dead[t]) v += volume(t);
    }
    return v;
  }

  SurfaceMesh result() const {
    SurfaceMesh out;
    std::vector<int> remap(pos.size(), -1);
    for (int v = 0; v < static_cast<int>(pos.size()); ++v) {
      if (!vert_dead[v] && !vt[v].empty()) remap[v] = out.add_vertex(pos[v], vmat[v]);
    }
    for (int t = 0; t < static_cast<int>(tri.size()); ++t) {
      if (!tri_dead[t]) out.add_triangle(remap[tri[t][0]], remap[tri[t][1]], remap[tri[t][2]], tmat[t]);
    }
    return out;
  }
};

}  // namespace

MeshQualityStats improve_mesh_quality(SurfaceMesh& mesh, const MeshQualityOptions& options) {
  Work w(mesh, options);
  for (int pass = 0; pass < options.passes; ++pass) {
    w.split_pass();
    w.collapse_pass();
    w.flip_pass();
    const double before = w.total_volume();
    w.smooth_pass();
    w.stats.volume_change += std::abs(w.total_volume() - before);
  }
  mesh = w.result();
  return w.stats;
}

int pinch_singular_vertices(SurfaceMesh& mesh) {
  const MeshConnectivity conn(mesh);
  const auto& tris = mesh.triangles();
  SurfaceMesh out;
  for (int v = 0; v < mesh.vertex_count(); ++v) out.add_vertex(mesh.positions()[v], mesh.vertex_materials()[v]);
  std::vector<std::array<int, 3>> tv(tris.size());
  for (int t = 0; t < mesh.triangle_count(); ++t) tv[t] = tris[t].v;
  int added = 0;
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const std::vector<std::vector<int>> fans = conn.fans(v);
    // The first fan keeps v; every other fan gets a copy of it.
    for (size_t f = 1; f < fans.size(); ++f) {
      const int copy = out.add_vertex(mesh.positions()[v], mesh.vertex_materials()[v]);
      ++added;
      for (int t : fans[f]) {
        for (int& x : tv[t]) {
          if (x == v) x = copy;
        }
      }
    }
  }
  for (int t = 0; t < mesh.triangle_count(); ++t) out.add_triangle(tv[t][0], tv[t][1], tv[t][2], tris[t].material);
  mesh = std::move(out);
  return added;
}

int remove_debris(SurfaceMesh& mesh, double size) {
  const std::vector<int> component = vertex_components(mesh);
  std::vector<Aabb> box(mesh.vertex_count());
  for (const Triangle& t : mesh.triangles()) {
    for (int v : t.v) box[component[v]].extend(mesh.positions()[v]);
  }
  std::vector<char> debris(mesh.vertex_count(), 0);
  int removed = 0;
  for (int c = 0; c < mesh.vertex_count(); ++c) {
    if (box[c].empty() || !(box[c].size().array() < size).all()) continue;
    debris[c] = 1;
    ++removed;
  }
  if (removed > 0) mesh.remove_triangles([&](const Triangle& t) { return debris[component[t.v[0]]] != 0; });
  return removed;
}

}  // namespace meniscus::tracker

namespace meniscus::tracker {

std::vector<std::pair<std::string, double>> MeshQualityStats::fields() const {
  // volume_change is left out: stats.jsonl has never carried it, and its lines must not change.
  return {{"splits", splits}, {"collapses", collapses}, {"flips", flips}, {"smoothed", smoothed},
          {"pinches", pinches}, {"debris", debris}, {"rejected", rejected}};
}

}  // namespace meniscus::tracker
