// RLS redistancing by exact point-triangle distances to the contoured interfaces, with each
// region's volume kept.
#include "tracker/redistance_rls.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "tracker/rls_contour.hpp"
#include "tracker/triangle_grid.hpp"

namespace meniscus::tracker {

namespace {

struct RegionSize {
  double volume = 0, area = 0;
};

std::map<int, RegionSize> sizes(const std::vector<RegionMesh>& contours) {
  std::map<int, RegionSize> out;
  for (const RegionMesh& r : contours) {
    RegionSize& s = out[r.code];
    s.volume = enclosed_volume(r.mesh.positions, r.mesh.triangles);
    s.area = surface_area(r.mesh.positions, r.mesh.triangles);
  }
  return out;
}

}  // namespace

void redistance_rls(RegionalLevelSet& rls) {
  // One triangle soup of all interfaces; a surface shared by two regions appears twice, which
  // does not change a nearest distance.
  const std::vector<RegionMesh> contours = contour_regions(rls);
  std::vector<Vec3> positions;
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> code_of;  // per triangle, its region
  for (const RegionMesh& r : contours) {
    const int base = static_cast<int>(positions.size());
    positions.insert(positions.end(), r.mesh.positions.begin(), r.mesh.positions.end());
    for (const auto& t : r.mesh.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    code_of.resize(triangles.size(), r.code);
  }
  if (triangles.empty()) return;
  const Srg& g = rls.grid();
  // Exact out to beyond the reach of the band test (band + half a background cell's
  // diagonal), so that clamped far nodes never look like band nodes and grow the band.
  const double radius = rls.options().band * g.h() + (0.5 * std::sqrt(3.0) + 1.0) * g.spacing(0);
  const TriangleGrid bins(positions, triangles, 2 * g.h());
  RegionalLevelSet::LevelValues values = rls.values();
  auto& fine = values[Srg::kFinest];
  std::vector<int> nearest(fine.size(), -1);  // the region whose interface is nearest, in reach
  tbb::parallel_for(0, g.node_count(Srg::kFinest), [&](int i) {
    const TriangleGrid::Nearest n = bins.nearest(g.node_position(Srg::kFinest, i), radius);
    if (n.triangle >= 0 && n.distance < radius) {
      fine[i].d = static_cast<float>(n.distance);
      nearest[i] = code_of[n.triangle];
    } else {
      fine[i].d = std::max<float>(fine[i].d, static_cast<float>(radius));
    }
  });
  RegionalLevelSet::restrict_to_coarse(g, values);
  rls.assign(g, values);
  // The new interfaces cut chords through the old ones and so enclose a little less each
  // time (about 1% of a drop of radius 5h): move each region's interface out by the volume it
  // lost over its area, along the distance; a few Newton steps.
  const std::map<int, RegionSize> before = sizes(contours);
  const float least = static_cast<float>(1e-3 * g.h());  // codes stay: d only approaches 0
  for (int step = 0; step < 3; ++step) {
    std::map<int, double> offset;
    for (const auto& [code, now] : sizes(contour_regions(rls))) {
      const auto b = before.find(code);
      if (b == before.end() || now.area <= 0 || std::abs(b->second.volume - now.volume) < 2e-5 * b->second.volume) continue;
      offset[code] = std::clamp((b->second.volume - now.volume) / now.area, -0.25 * g.h(), 0.25 * g.h());
    }
    if (offset.empty()) break;
    tbb::parallel_for(0, g.node_count(Srg::kFinest), [&](int i) {
      const auto o = nearest[i] > 0 ? offset.find(nearest[i]) : offset.end();
      if (o == offset.end()) return;
      const double moved = fine[i].code == nearest[i] ? fine[i].d + o->second : fine[i].d - o->second;
      fine[i].d = std::max(least, static_cast<float>(moved));
    });
    RegionalLevelSet::restrict_to_coarse(g, values);
    rls.assign(g, values);
  }
}

}  // namespace meniscus::tracker
