// Tangential smoothing (paper §7): each free vertex moves part of the way to the centroid of
// its one-ring, within its tangent plane, unless an incident triangle would fold; a twin moves
// with its partner, locked and feature vertices stay.
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "tracker/quality_mesh.hpp"

namespace meniscus::tracker {
namespace {

// The move of v, or zero when v stays.
Vec3 smoothing_move(const QualityMesh& q, int v) {
  const std::vector<int> ring = q.conn.one_ring(v);
  Vec3 c = Vec3::Zero(), nrm = Vec3::Zero();
  for (int w : ring) c += q.pos[w];
  c /= static_cast<double>(ring.size());
  for (int t : q.conn.triangles_at(v)) nrm += q.normal(t);
  if (nrm.norm() == 0) return Vec3::Zero();
  nrm.normalize();
  Vec3 d = q.o.smoothing * (c - q.pos[v]);
  d -= d.dot(nrm) * nrm;
  if (q.folds_if_moved(v, d)) return Vec3::Zero();  // no incident triangle may fold
  return d.norm() < 1e-9 * q.o.h ? Vec3::Zero() : d;
}

}  // namespace

void smooth_pass(QualityMesh& q) {
  if (q.o.smoothing <= 0) return;
  const int n = static_cast<int>(q.pos.size());
  std::vector<Vec3> moved = q.pos;
  // Every move reads the positions before the sweep and writes its own vertex and twin (the
  // pair's lower index moves both), so the vertices run in parallel with the same outcome.
  q.stats.smoothed += tbb::parallel_reduce(
      tbb::blocked_range<int>(0, n), 0,
      [&](const tbb::blocked_range<int>& r, int count) {
        for (int v = r.begin(); v < r.end(); ++v) {
          const int twin = q.twins.of(v);
          if (q.vert_dead[v] || q.conn.triangles_at(v).empty() || twin == ContactTwins::kLocked ||
              (twin >= 0 && twin < v) || q.feature_vertex(v)) {
            continue;
          }
          const Vec3 d = smoothing_move(q, v);
          if (d == Vec3::Zero()) continue;
          moved[v] = q.pos[v] + d;
          if (twin >= 0) moved[twin] = moved[v];
          ++count;
        }
        return count;
      },
      [](int x, int y) { return x + y; });
  q.pos = std::move(moved);
  q.checkpoint();
}

}  // namespace meniscus::tracker
