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

// Redistancing against the contour cuts chords: without the volume step a drop of radius 5 h
// lost about 1.2% each time (so a drop kept as RLS for 100 frames would lose most of itself).
TEST(Redistance, RepeatedRedistancingKeepsEachRegionsVolume) {
  const double h = 1.0 / 40;
  RegionalLevelSet rls(testing::unit_box(), h);
  const int small = rls.add_region(kFirstLiquid), big = rls.add_region(kFirstLiquid + 1);
  rls.initialize({{small, [&](const Vec3& x) { return (x - Vec3(0.3, 0.5, 0.5)).norm() - 5 * h; }},
                  {big, [&](const Vec3& x) { return (x - Vec3(0.65, 0.5, 0.5)).norm() - 0.2; }}});
  auto volumes = [&] {
    std::vector<double> v;
    for (const auto& r : contour_regions(rls)) {
      if (r.code > 0) v.push_back(enclosed_volume(r.mesh.positions, r.mesh.triangles));
    }
    return v;
  };
  const std::vector<double> v0 = volumes();
  ASSERT_EQ(v0.size(), 2u);
  for (int i = 0; i < 8; ++i) redistance_rls(rls);
  const std::vector<double> v = volumes();
  EXPECT_NEAR(v[0], v0[0], 1e-3 * v0[0]) << "the drop of radius 5 h";
  EXPECT_NEAR(v[1], v0[1], 1e-3 * v0[1]) << "the ball of radius 0.2";
}

}  // namespace
}  // namespace meniscus::tracker
