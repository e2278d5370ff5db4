// Edge split (paper §7): edges longer than max_edge * h get a midpoint, longest first; on a
// contact interface the twin edge is split at the same point, and the two midpoints are twins.
#include <algorithm>

#include "tracker/quality_mesh.hpp"

namespace meniscus::tracker {
namespace {

int split(QualityMesh& q, int a, int b, const Vec3& p) {
  const EdgeTriangles e = q.conn.edge(a, b);
  const int t1 = e.forward, t2 = e.backward;
  const int c = q.conn.opposite(t1, a, b), d = q.conn.opposite(t2, a, b);
  const int m = q.add_vertex(p, q.vmat[a]);
  const MaterialId mat = q.tmat[t1];
  q.conn.set_triangle(t1, {a, m, c});
  q.conn.set_triangle(t2, {b, m, d});
  q.add_triangle({m, b, c}, mat);
  q.add_triangle({m, a, d}, mat);
  ++q.stats.splits;
  return m;
}

bool try_split(QualityMesh& q, int a, int b) {
  if (!q.conn.edge(a, b).manifold()) return false;
  const ContactTwins::EdgePlan plan = q.twins.plan(a, b);
  if (plan.refused) return ++q.stats.rejected, false;
  const Vec3 p = 0.5 * (q.pos[a] + q.pos[b]);
  if (plan.mirrored) {
    if (!q.conn.edge(plan.ta, plan.tb).manifold()) return ++q.stats.rejected, false;
    const int m = split(q, a, b, p), m2 = split(q, plan.ta, plan.tb, p);
    q.twins.pair(m, m2);
    return true;
  }
  split(q, a, b, p);
  return true;
}

}  // namespace

void split_pass(QualityMesh& q) {
  if (!q.o.split) return;
  auto e = q.edges();
  const double lim = q.o.max_edge * q.o.h;
  std::erase_if(e, [&](const auto& x) { return q.length(x) <= lim; });
  std::stable_sort(e.begin(), e.end(), [&](const auto& x, const auto& y) { return q.length(x) > q.length(y); });
  for (const auto& [a, b] : e) {
    if (!q.vert_dead[a] && !q.vert_dead[b] && (q.pos[a] - q.pos[b]).norm() > lim && try_split(q, a, b)) q.checkpoint();
  }
}

}  // namespace meniscus::tracker
