// Edge collapse (paper §7): edges shorter than min_edge * h are collapsed, shortest first within
// each tile (tracker/quality_tiles), under the link condition, without folds, long edges or a
// volume change above the bound; a feature vertex or the one end on a contact interface stays
// where it is, and otherwise the merged vertex goes where the material keeps its volume.
#include <algorithm>
#include <array>
#include <iterator>

#include "tracker/quality_mesh.hpp"

namespace meniscus::tracker {
namespace {

// Triangle t's corners once a and b are merged at p.
std::array<Vec3, 3> merged_corners(const QualityMesh& q, int t, int a, int b, const Vec3& p) {
  const std::array<int, 3>& w = q.conn.triangle(t);
  std::array<Vec3, 3> x;
  for (int i = 0; i < 3; ++i) x[i] = w[i] == a || w[i] == b ? p : q.pos[w[i]];
  return x;
}

// Whether collapsing b into a, with a moved to p, keeps the mesh manifold and well shaped.
bool collapse_ok(const QualityMesh& q, int a, int b, const Vec3& p, double& dv) {
  const EdgeTriangles e = q.conn.edge(a, b);
  if (!e.manifold()) return false;
  const int t1 = e.forward, t2 = e.backward;
  const int c = q.conn.opposite(t1, a, b), d = q.conn.opposite(t2, a, b);
  const std::vector<int> na = q.conn.one_ring(a), nb = q.conn.one_ring(b);
  std::vector<int> common, all;
  std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
  std::set_union(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(all));
  if (common.size() != 2 || !std::binary_search(common.begin(), common.end(), c) ||
      !std::binary_search(common.begin(), common.end(), d)) {
    return false;  // the link condition
  }
  if (all.size() < 6) return false;  // all includes a and b: a tetrahedron would flatten
  const double max_len = q.o.max_edge * q.o.h;
  dv = -q.volume(t1) - q.volume(t2);
  for (int v : {a, b}) {
    for (int t : q.conn.triangles_at(v)) {
      if (t == t1 || t == t2) continue;
      const std::array<Vec3, 3> x = merged_corners(q, t, a, b, p);
      const Vec3 before = q.normal(t), after = (x[1] - x[0]).cross(x[2] - x[0]);
      if (after.dot(before) <= 0.2 * after.norm() * before.norm() || after.norm() < 1e-12 * q.o.h * q.o.h) return false;
      for (int i = 0; i < 3; ++i) {
        if ((x[i] - x[(i + 1) % 3]).norm() > max_len) return false;
      }
      dv += QualityMesh::volume_of(x[0], x[1], x[2]) - q.volume(t);
    }
  }
  return std::abs(dv) <= q.o.max_volume_change * q.h3();
}

// The collapse's volume change is affine in where a goes: dv(p) = dv(x) + grad . (p - x). The
// place on the line from x along grad where it is zero keeps the material's volume.
Vec3 volume_keeping_place(const QualityMesh& q, int a, int b, const Vec3& x) {
  const EdgeTriangles e = q.conn.edge(a, b);
  double dv = -q.volume(e.forward) - q.volume(e.backward);
  Vec3 grad = Vec3::Zero();
  for (int v : {a, b}) {
    for (int t : q.conn.triangles_at(v)) {
      if (t == e.forward || t == e.backward) continue;
      const std::array<int, 3>& w = q.conn.triangle(t);
      const std::array<Vec3, 3> y = merged_corners(q, t, a, b, x);
      const int moved = w[0] == a || w[0] == b ? 0 : w[1] == a || w[1] == b ? 1 : 2;
      dv += QualityMesh::volume_of(y[0], y[1], y[2]) - q.volume(t);
      grad += y[(moved + 1) % 3].cross(y[(moved + 2) % 3]) / 6.0;
    }
  }
  const double g2 = grad.squaredNorm();
  return g2 > 0 ? Vec3(x - dv / g2 * grad) : x;
}

void collapse(QualityMesh& q, MeshQualityStats& st, int a, int b, const Vec3& p) {
  const EdgeTriangles e = q.conn.edge(a, b);
  q.conn.remove_triangle(e.forward);
  q.conn.remove_triangle(e.backward);
  const std::vector<int> moving = q.conn.triangles_at(b);
  for (int t : moving) {
    std::array<int, 3> v = q.conn.triangle(t);
    for (int& x : v) {
      if (x == b) x = a;
    }
    q.conn.set_triangle(t, v);
  }
  q.vert_dead[b] = 1;
  q.pos[a] = p;
  ++st.collapses;
}

// How the first side collapses {a, b}: the end that stays (a feature vertex, or the one end on
// a contact interface), where it goes and the volume change; reads only the one-rings of a and
// b. False, counted in st.rejected, when a check refuses it.
struct CollapsePlan {
  int keep = -1, gone = -1;
  Vec3 p = Vec3::Zero();
  double dv = 0;
  ContactTwins::EdgePlan twins;
};

bool plan_collapse(const QualityMesh& q, MeshQualityStats& st, int a, int b, CollapsePlan& c) {
  if (!q.conn.edge(a, b).manifold()) return false;
  c.twins = q.twins.plan(a, b);
  if (c.twins.refused) return ++st.rejected, false;
  const bool fa = q.feature_vertex(a) || (c.twins.ta >= 0 && c.twins.tb < 0);
  const bool fb = q.feature_vertex(b) || (c.twins.tb >= 0 && c.twins.ta < 0);
  if (fa && fb) return ++st.rejected, false;
  c.keep = fb ? b : a, c.gone = fb ? a : b;
  // A free edge collapses to the point near its midpoint that keeps the volume (as El Topo
  // places it); the midpoint itself when that point would fold a triangle.
  c.p = q.pos[c.keep];
  if (!fa && !fb) {
    const Vec3 mid = 0.5 * (q.pos[a] + q.pos[b]);
    c.p = volume_keeping_place(q, c.keep, c.gone, mid);
    // Not far off the edge (a ring almost flat across a fold has a small gradient).
    if ((c.p - mid).norm() > 0.25 * (q.pos[a] - q.pos[b]).norm() || !collapse_ok(q, c.keep, c.gone, c.p, c.dv)) c.p = mid;
  }
  if (!collapse_ok(q, c.keep, c.gone, c.p, c.dv)) return ++st.rejected, false;
  return true;
}

bool try_collapse(QualityMesh& q, MeshQualityStats& st, int a, int b) {
  CollapsePlan c;
  if (!plan_collapse(q, st, a, b, c)) return false;
  if (c.twins.mirrored) {
    const int k2 = q.twins.of(c.keep), g2 = q.twins.of(c.gone);
    double dv2;
    if (!collapse_ok(q, k2, g2, c.p, dv2)) return ++st.rejected, false;
    collapse(q, st, c.keep, c.gone, c.p);
    collapse(q, st, k2, g2, c.p);
    st.volume_change += std::abs(c.dv) + std::abs(dv2);
    return true;
  }
  collapse(q, st, c.keep, c.gone, c.p);
  st.volume_change += std::abs(c.dv);
  return true;
}

}  // namespace

void collapse_pass(QualityMesh& q) {
  if (!q.o.collapse) return;
  auto e = q.edges();
  const double lim = q.o.min_edge * q.o.h;
  std::erase_if(e, [&](const auto& x) { return q.length(x) >= lim; });
  std::stable_sort(e.begin(), e.end(), [&](const auto& x, const auto& y) { return q.length(x) < q.length(y); });
  // The first side's checks read only the one-rings of the edge's ends, so they run before the
  // tile's footprint check; most short edges stop there.
  const auto wanted = [&](int a, int b, MeshQualityStats& st) {
    CollapsePlan c;
    return !q.vert_dead[a] && !q.vert_dead[b] && (q.pos[a] - q.pos[b]).norm() < lim && plan_collapse(q, st, a, b, c);
  };
  // The operation plans again on the same state (the same plan, counted once) before the twins.
  sweep_edges_in_tiles(q, e, wanted, [&](int a, int b, MeshQualityStats& st) {
    if (try_collapse(q, st, a, b)) q.checkpoint();
  });
}

}  // namespace meniscus::tracker
