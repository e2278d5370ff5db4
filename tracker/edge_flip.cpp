// Delaunay edge flips (paper §7): an edge whose opposite angles sum above pi is flipped,
// unless it is a feature, the flip would fold or duplicate an edge, or change the volume too
// much; on a contact interface the twin edge flips too, or neither does. The quad's corners
// then give the material back the volume the flip changed. The candidates are the edges that
// want a flip as the pass begins, taken tile by tile (tracker/quality_tiles).
#include <algorithm>
#include <array>
#include <cmath>

#include <tbb/parallel_for.h>

#include "tracker/quality_mesh.hpp"

namespace meniscus::tracker {
namespace {

constexpr double kPi = 3.14159265358979;

double angle_at(const Vec3& apex, const Vec3& p, const Vec3& r) {
  const Vec3 u = p - apex, v = r - apex;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

// Whether flipping (a, b) is allowed and wanted, with its volume change.
bool flip_ok(const QualityMesh& q, int a, int b, bool require_delaunay, int& c, int& d, double& dv) {
  const EdgeTriangles e = q.conn.edge(a, b);
  if (!e.manifold()) return false;
  const int t1 = e.forward, t2 = e.backward;
  c = q.conn.opposite(t1, a, b), d = q.conn.opposite(t2, a, b);
  const auto& p = q.pos;
  // The Delaunay test first: most edges pass it, and it is the cheapest check.
  if (require_delaunay && angle_at(p[c], p[a], p[b]) + angle_at(p[d], p[b], p[a]) <= kPi + 1e-6) return false;
  if (c == d || q.conn.triangles_at(a).size() <= 3 || q.conn.triangles_at(b).size() <= 3) return false;
  if (q.conn.edge(c, d).count > 0) return false;  // (c, d) exists already
  const Vec3 n1 = q.normal(t1), n2 = q.normal(t2);
  if (n1.dot(n2) < q.cos_feature * n1.norm() * n2.norm()) return false;  // a feature
  const Vec3 m1 = (p[d] - p[a]).cross(p[c] - p[a]), m2 = (p[b] - p[d]).cross(p[c] - p[d]);
  const Vec3 avg = n1 + n2;
  if (m1.dot(avg) <= 0 || m2.dot(avg) <= 0) return false;  // would fold
  dv = QualityMesh::volume_of(p[a], p[d], p[c]) + QualityMesh::volume_of(p[d], p[b], p[c]) - q.volume(t1) -
       q.volume(t2);
  return std::abs(dv) <= q.o.max_volume_change * q.h3();
}

void flip(QualityMesh& q, MeshQualityStats& st, int a, int b) {
  const EdgeTriangles e = q.conn.edge(a, b);
  const int c = q.conn.opposite(e.forward, a, b), d = q.conn.opposite(e.backward, a, b);
  q.conn.set_triangle(e.forward, {a, d, c});
  q.conn.set_triangle(e.backward, {d, b, c});
  ++st.flips;
}

bool try_flip(QualityMesh& q, MeshQualityStats& st, int a, int b) {
  int c, d;
  double dv;
  if (!flip_ok(q, a, b, true, c, d, dv)) return false;
  const int ta = q.twins.of(a), tb = q.twins.of(b), tc = q.twins.of(c), td = q.twins.of(d);
  const int none = ContactTwins::kNone;
  if (ta != none || tb != none || tc != none || td != none) {
    // The quad touches a contact: all four corners must have twins that form the same quad.
    if (ta < 0 || tb < 0 || tc < 0 || td < 0) return ++st.rejected, false;
    int c2, d2;
    double dv2;
    if (!flip_ok(q, ta, tb, false, c2, d2, dv2) || std::minmax(c2, d2) != std::minmax(tc, td)) {
      return ++st.rejected, false;
    }
    flip(q, st, a, b), flip(q, st, ta, tb);
    // Moving the quad along one side's gradient gives the other side back its change too.
    q.give_volume(std::array{a, b, c, d}, -dv);
    st.volume_change += std::abs(dv) + std::abs(dv2);
    return true;
  }
  flip(q, st, a, b);
  q.give_volume(std::array{a, b, c, d}, -dv);
  st.volume_change += std::abs(dv);
  return true;
}

}  // namespace

void flip_pass(QualityMesh& q) {
  if (!q.o.flip) return;
  // The whole test of one side reads only the quad, so it runs before the tile's footprint check.
  const auto wanted = [&](int a, int b, MeshQualityStats&) {
    int c, d;
    double dv;
    return !q.vert_dead[a] && !q.vert_dead[b] && flip_ok(q, a, b, true, c, d, dv);
  };
  // The candidates: the edges that want a flip as the pass begins (tested in parallel; a flip
  // makes its quad's edges Delaunay, and the next pass sees what it changed further out).
  const std::vector<std::pair<int, int>> all = q.edges();
  std::vector<char> keep(all.size(), 0);
  tbb::parallel_for(size_t(0), all.size(), [&](size_t i) {
    MeshQualityStats unused;  // the one-side test counts nothing
    keep[i] = wanted(all[i].first, all[i].second, unused);
  });
  std::vector<std::pair<int, int>> candidates;
  for (size_t i = 0; i < all.size(); ++i) {
    if (keep[i]) candidates.push_back(all[i]);
  }
  sweep_edges_in_tiles(q, candidates, wanted, [&](int a, int b, MeshQualityStats& st) {
    if (try_flip(q, st, a, b)) q.checkpoint();
  });
}

}  // namespace meniscus::tracker
