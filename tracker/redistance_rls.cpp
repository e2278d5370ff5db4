// RLS redistancing by exact point-triangle distances to the contoured interfaces.
#include "tracker/redistance_rls.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "tracker/rls_contour.hpp"
#include "tracker/triangle_grid.hpp"

namespace meniscus::tracker {

void redistance_rls(RegionalLevelSet& rls) {
  // One triangle soup of all interfaces; a surface shared by two regions appears twice, which
  // does not change a nearest distance.
  std::vector<Vec3> positions;
  std::vector<std::array<int, 3>> triangles;
  for (const RegionMesh& r : contour_regions(rls)) {
    const int base = static_cast<int>(positions.size());
    positions.insert(positions.end(), r.mesh.positions.begin(), r.mesh.positions.end());
    for (const auto& t : r.mesh.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  if (triangles.empty()) return;
  const Srg& g = rls.grid();
  // Exact out to beyond the reach of the band test (band + half a background cell's
  // diagonal), so that clamped far nodes never look like band nodes and grow the band.
  const double radius = rls.options().band * g.h() + (0.5 * std::sqrt(3.0) + 1.0) * g.spacing(0);
  const TriangleGrid bins(positions, triangles, 2 * g.h());
  RegionalLevelSet::LevelValues values = rls.values();
  auto& fine = values[Srg::kFinest];
  tbb::parallel_for(0, g.node_count(Srg::kFinest), [&](int i) {
    const double d = bins.distance(g.node_position(Srg::kFinest, i), radius);
    fine[i].d = static_cast<float>(d < radius ? d : std::max<double>(fine[i].d, radius));
  });
  RegionalLevelSet::restrict_to_coarse(g, values);
  rls.assign(g, std::move(values));
}

}  // namespace meniscus::tracker
