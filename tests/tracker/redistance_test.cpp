// Point-triangle distances and RLS redistancing: a distorted distance becomes a distance again,
// without moving the interface.
#include <gtest/gtest.h>

#include "test_util.hpp"

#include "tracker/point_triangle.hpp"
#include "tracker/redistance_rls.hpp"
#include "tracker/rls_contour.hpp"

namespace meniscus::tracker {
namespace {

TEST(PointTriangle, VertexEdgeAndFaceRegions) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_NEAR(point_triangle_distance(Vec3(0.2, 0.2, 0.5), a, b, c), 0.5, 1e-15);   // face
  EXPECT_NEAR(point_triangle_distance(Vec3(0.5, -1, 0), a, b, c), 1.0, 1e-15);      // edge ab
  EXPECT_NEAR(point_triangle_distance(Vec3(-1, -1, 0), a, b, c), std::sqrt(2.0), 1e-15);  // vertex a
  EXPECT_NEAR(point_triangle_distance(Vec3(1, 1, 0), a, b, c), std::sqrt(0.5), 1e-15);    // edge bc
  EXPECT_NEAR(point_triangle_distance(Vec3(3, 0, 4), a, b, c), std::sqrt(4.0 + 16.0), 1e-15);  // vertex b
}

TEST(Redistance, DistortedDistanceBecomesADistance) {
  const double h = 1.0 / 64;
  RegionalLevelSet rls(testing::unit_box(), h);
  const int k = rls.add_region(kFirstLiquid);
  // Three times the true distance: the same interface, a badly scaled d.
  rls.initialize({{k, [](const Vec3& x) { return 3.0 * ((x - Vec3(0.5, 0.5, 0.5)).norm() - 0.3); }}});
  auto volume = [&] {
    const auto r = contour_regions(rls);
    return enclosed_volume(r[0].mesh.positions, r[0].mesh.triangles);
  };
  const double v0 = volume();
  EXPECT_NEAR(rls.sample(Vec3(0.5, 0.5, 0.85)).d, 0.15, 1e-3);
  redistance_rls(rls);
  for (double z : {0.81, 0.83, 0.845, 0.78, 0.76}) {  // within the band (3 h) on both sides
    const double truth = std::abs(z - 0.5 - 0.3);
    EXPECT_NEAR(rls.sample(Vec3(0.5, 0.5, z)).d, truth, 0.1 * h) << z;
  }
  EXPECT_EQ(rls.sample(Vec3(0.5, 0.5, 0.5)).code, k);
  EXPECT_NEAR(volume(), v0, 2e-3 * v0);
}

}  // namespace
}  // namespace meniscus::tracker
