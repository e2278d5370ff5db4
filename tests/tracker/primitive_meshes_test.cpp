// Icospheres and boxes: closed, manifold, outward, with the analytic volume.
#include <gtest/gtest.h>

#include <numbers>

#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"

namespace meniscus::tracker {
namespace {

TEST(Icosphere, ClosedManifoldWithSphereVolume) {
  const double r = 0.3;
  const SurfaceMesh s = make_icosphere({0.5, 0.5, 0.5}, r, 1.0 / 64, kFirstLiquid);
  const MeshReport rep = validate(s);
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  const MaterialReport& m = rep.materials.at(0);
  EXPECT_EQ(m.boundary_edges, 0);
  EXPECT_EQ(m.nonmanifold_edges, 0);
  EXPECT_EQ(m.nonmanifold_vertices, 0);
  EXPECT_EQ(m.misoriented_edges, 0);
  const double exact = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(m.volume, exact, 0.01 * exact);
  EXPECT_LT(m.volume, exact);  // inscribed polyhedron
  // Euler characteristic of a sphere: V - E + F = 2 with E = 3F/2.
  EXPECT_EQ(s.vertex_count() - s.triangle_count() / 2, 2);
}

TEST(Icosphere, EdgeLengthFollowsTarget) {
  for (double target : {0.2, 0.05, 0.02}) {
    const SurfaceMesh s = make_icosphere(Vec3::Zero(), 1.0, target, kFirstLiquid);
    double longest = 0;
    for (const auto& t : s.triangles()) {
      for (int k = 0; k < 3; ++k) {
        longest = std::max(longest, (s.positions()[t.v[k]] - s.positions()[t.v[(k + 1) % 3]]).norm());
      }
    }
    EXPECT_LE(longest, 1.3 * target) << "target " << target;
    EXPECT_GE(longest, 0.4 * target) << "target " << target;
  }
}

TEST(Box, ClosedManifoldExactVolume) {
  const SurfaceMesh b = make_box({0.1, 0.2, 0.3}, {0.5, 0.3, 0.9}, 0.05, kFirstLiquid + 1);
  const MeshReport rep = validate(b);
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  EXPECT_NEAR(rep.materials.at(0).volume, 0.4 * 0.1 * 0.6, 1e-12);
  EXPECT_EQ(b.vertex_count() - b.triangle_count() / 2, 2);
  for (const Vec3& p : b.positions()) {
    EXPECT_TRUE((p.array() >= Vec3(0.1, 0.2, 0.3).array() - 1e-15).all());
    EXPECT_TRUE((p.array() <= Vec3(0.5, 0.3, 0.9).array() + 1e-15).all());
  }
}

}  // namespace
}  // namespace meniscus::tracker

namespace meniscus::tracker {
namespace {

TEST(Lathe, CylinderAndTumblerAreClosedWithTheirVolumes) {
  const SurfaceMesh cyl = make_lathe({0.5, 0.1, 0.5}, {{0, 0}, {0.2, 0}, {0.2, 0.5}, {0, 0.5}}, 96, kFirstLiquid);
  MeshReport r = validate(cyl);
  ASSERT_TRUE(r.ok()) << r.first_defect();
  const double poly = 0.5 * 96 * std::sin(2 * std::numbers::pi / 96) * 0.04 * 0.5;  // inscribed prism
  EXPECT_NEAR(r.materials[0].volume, poly, 1e-12);
  // A glass: outer radius 0.3, height 0.6, wall 0.02, base 0.05.
  const SurfaceMesh glass = make_lathe({0.5, 0, 0.5}, {{0, 0}, {0.3, 0}, {0.3, 0.6}, {0.28, 0.6}, {0.28, 0.05}, {0, 0.05}},
                                       128, kSolid);
  r = validate(glass);
  ASSERT_TRUE(r.ok()) << r.first_defect();
  const double k = 0.5 * 128 * std::sin(2 * std::numbers::pi / 128);
  EXPECT_NEAR(r.materials[0].volume, k * (0.09 * 0.6 - 0.0784 * 0.55), 1e-9);
}

}  // namespace
}  // namespace meniscus::tracker
