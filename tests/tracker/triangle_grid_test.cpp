// TriangleGrid (tracker/triangle_grid): the bins a segment passes through hold every triangle
// it hits, against a brute-force test of all triangles.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "tracker/point_triangle.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/triangle_grid.hpp"

namespace meniscus::tracker {
namespace {

TEST(TriangleGrid, TheBinsAlongASegmentHoldEveryTriangleItHits) {
  SurfaceMesh s = make_icosphere({0.5, 0.5, 0.5}, 0.2, 0.02, kFirstLiquid);
  s.append(make_box({0.45, 0.3, 0.3}, {0.55, 0.7, 0.7}, 0.02, kFirstLiquid + 1));
  const std::vector<std::array<int, 3>> corners = triangle_corners(s);
  const TriangleGrid grid(s.positions(), corners, 0.03);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.2, 0.8);
  int hits = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 a(u(rng), u(rng), u(rng));
    Vec3 d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    if (k % 4 == 0) d = Vec3::Unit(k / 4 % 3);  // along an axis too
    d.normalize();
    const double length = 0.1;
    const std::vector<int> along = grid.along(a, a + length * d);
    ASSERT_TRUE(std::is_sorted(along.begin(), along.end()));
    for (int t = 0; t < static_cast<int>(corners.size()); ++t) {
      const auto& c = corners[t];
      if (!ray_triangle(a, d, s.positions()[c[0]], s.positions()[c[1]], s.positions()[c[2]], length)) continue;
      ++hits;
      EXPECT_TRUE(std::binary_search(along.begin(), along.end(), t)) << "segment " << k << ", triangle " << t;
    }
  }
  EXPECT_GT(hits, 200) << "the segments hit the meshes";
}

}  // namespace
}  // namespace meniscus::tracker
