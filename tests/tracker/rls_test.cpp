// The RLS field end to end: initialisation, contouring into closed meshes with coincident
// contact interfaces, advection (translation returns a sphere; BFECC beats SL), and region
// rearrangement.
#include <gtest/gtest.h>

#include "test_util.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <numbers>

#include "tracker/advect_rls.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/redistance_rls.hpp"
#include "tracker/region_rearrange.hpp"
#include "tracker/rls_contour.hpp"

namespace meniscus::tracker {
namespace {

using testing::sphere_volume;
using testing::unit_box;

std::function<double(const Vec3&)> sphere(Vec3 c, double r) {
  return [c, r](const Vec3& x) { return (x - c).norm() - r; };
}

SurfaceMesh as_surface(const std::vector<RegionMesh>& regions) {
  SurfaceMesh s;
  for (const auto& r : regions) {
    const int base = s.vertex_count();
    for (const auto& p : r.mesh.positions) s.add_vertex(p, r.mesh.material);
    for (const auto& t : r.mesh.triangles) s.add_triangle(base + t[0], base + t[1], base + t[2], r.mesh.material);
  }
  return s;
}

double region_volume(const RegionalLevelSet& rls, int code) {
  for (const auto& r : contour_regions(rls)) {
    if (r.code == code) return enclosed_volume(r.mesh.positions, r.mesh.triangles);
  }
  return 0.0;
}

TEST(Rls, SphereContoursToAClosedMeshOfItsVolume) {
  RegionalLevelSet rls(unit_box(), 1.0 / 64);
  const int k = rls.add_region(kFirstLiquid);
  rls.initialize({{k, sphere({0.5, 0.5, 0.5}, 0.25)}});
  EXPECT_EQ(rls.sample(Vec3(0.5, 0.5, 0.5)).code, k);
  EXPECT_EQ(rls.sample(Vec3(0.05, 0.5, 0.5)).code, 0);
  EXPECT_NEAR(rls.sample(Vec3(0.5, 0.5, 0.8)).d, 0.05, 0.002);
  const auto regions = contour_regions(rls);
  ASSERT_EQ(regions.size(), 1u);
  const auto rep = validate(as_surface(regions));
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  EXPECT_NEAR(rep.materials[0].volume, sphere_volume(0.25), 0.01 * sphere_volume(0.25));
}

TEST(Rls, TouchingRegionsShareACoincidentInterface) {
  // A sphere cut by the plane x = c (between grid nodes) into two regions of different materials.
  const double c = 0.5 + 0.37 / 48;
  RegionalLevelSet rls(unit_box(), 1.0 / 48);
  const int a = rls.add_region(kFirstLiquid), b = rls.add_region(kFirstLiquid + 1);
  const auto ball = sphere({0.5, 0.5, 0.5}, 0.3);
  rls.initialize({{a, ball},
                  {b, [ball, c](const Vec3& x) { return std::max(ball(x), c - x.x()); }}});
  const auto regions = contour_regions(rls);
  ASSERT_EQ(regions.size(), 2u);
  const auto rep = validate(as_surface(regions));
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  const double total = rep.materials[0].volume + rep.materials[1].volume;
  EXPECT_NEAR(total, sphere_volume(0.3), 0.01 * sphere_volume(0.3));
  // The plane is off centre by (c - 0.5): region a is larger by about 2 pi r^2 (c - 0.5).
  EXPECT_NEAR(rep.materials[0].volume - rep.materials[1].volume, 2 * std::numbers::pi * 0.09 * (c - 0.5),
              0.1 * 2 * std::numbers::pi * 0.09 * (c - 0.5));
  // Interface triangles (all vertices on x = c) of A and B: the same set, reversed.
  auto interface = [c](const MaterialMesh& m, bool flip) {
    std::set<std::array<std::array<double, 3>, 3>> s;
    for (const auto& t : m.triangles) {
      std::array<std::array<double, 3>, 3> tri;
      bool on = true;
      for (int i = 0; i < 3; ++i) {
        const Vec3& p = m.positions[t[flip ? 2 - i : i]];
        on &= std::abs(p.x() - c) < 1e-6;  // distances are floats
        tri[i] = {p.x(), p.y(), p.z()};
      }
      std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
      if (on) s.insert(tri);
    }
    return s;
  };
  const auto ia = interface(regions[0].mesh, false), ib = interface(regions[1].mesh, true);
  EXPECT_GT(ia.size(), 100u);
  EXPECT_EQ(ia, ib);
}

// Uniform translation by (0.3, 0.2, -0.1) over t in [0, 1], then back over [1, 2].
class ThereAndBack final : public VelocityField {
 public:
  Vec3 at(const Vec3&, double t) const override {
    return (t < 1.0 ? 1.0 : -1.0) * Vec3(0.3, 0.2, -0.1);
  }
};

double translation_volume_error(RlsScheme scheme, int steps) {
  RegionalLevelSet rls(unit_box(), 1.0 / 64);
  const int k = rls.add_region(kFirstLiquid);
  rls.initialize({{k, sphere({0.35, 0.4, 0.6}, 0.15)}});
  const double v0 = region_volume(rls, k);
  const ThereAndBack u;
  const double dt = 2.0 / steps;
  for (int i = 0; i < steps; ++i) advect_rls(rls, u, i * dt, dt, {scheme});
  EXPECT_EQ(rls.sample(Vec3(0.35, 0.4, 0.6)).code, k);
  return std::abs(region_volume(rls, k) - v0) / v0;
}

TEST(Rls, TranslatedSphereReturnsWithSmallVolumeError) {
  const double bfecc = translation_volume_error(RlsScheme::bfecc, 60);
  EXPECT_LT(bfecc, 0.01);
}

TEST(Rls, BfeccIsClearlyMoreAccurateThanSemiLagrangian) {
  // A rotation, where first-order SL smears the interface every step.
  RegionalLevelSet base(unit_box(), 1.0 / 48);
  const int k = base.add_region(kFirstLiquid);
  base.initialize({{k, sphere({0.5, 0.72, 0.5}, 0.12)}});
  const double v0 = region_volume(base, k);
  class Spin final : public VelocityField {
   public:
    Vec3 at(const Vec3& x, double) const override {
      return 2 * std::numbers::pi * Vec3(-(x.y() - 0.5), x.x() - 0.5, 0.0);
    }
  } u;
  std::map<RlsScheme, double> error;
  for (RlsScheme s : {RlsScheme::sl_linear, RlsScheme::bfecc}) {
    RegionalLevelSet rls = base;
    const int steps = 80;
    for (int i = 0; i < steps; ++i) advect_rls(rls, u, i * 1.0 / steps, 1.0 / steps, {s});
    error[s] = std::abs(region_volume(rls, k) - v0) / v0;
  }
  EXPECT_LT(error[RlsScheme::bfecc], 0.5 * error[RlsScheme::sl_linear])
      << "SL " << error[RlsScheme::sl_linear] << " BFECC " << error[RlsScheme::bfecc];
}

TEST(Rls, AdjacentMaterialsFollowEquation5) {
  RegionalLevelSet rls(unit_box(), 1.0 / 32);
  const int outer = rls.add_region(kFirstLiquid), inner = rls.add_region(kFirstLiquid + 1);
  rls.initialize({{outer, sphere({0.5, 0.5, 0.5}, 0.3)}, {inner, sphere({0.5, 0.5, 0.5}, 0.1)}});
  // Pretend the ether is water (material 5) above y = 0.5 and air below.
  rls.update_adjacent_materials([&](int level, int node) {
    return rls.grid().node_position(level, node).y() > 0.5 ? 5 : kAir;
  });
  EXPECT_EQ(rls.region(outer).adjacent, (std::vector<MaterialId>{kAir, 5}));
  EXPECT_TRUE(rls.region(inner).adjacent.empty());  // wholly inside another region
}

TEST(Rls, CutDumbbellBecomesTwoRegionsOfTheSameMaterial) {
  RegionalLevelSet rls(unit_box(), 1.0 / 48);
  const int k = rls.add_region(kFirstLiquid + 1);
  // Two balls joined by a neck whose radius may be zero: with 0 the neck is cut.
  auto dumbbell = [](double neck) {
    return [neck](const Vec3& x) {
      const double a = (x - Vec3(0.3, 0.5, 0.5)).norm() - 0.15, b = (x - Vec3(0.7, 0.5, 0.5)).norm() - 0.15;
      const double bar = std::max(std::hypot(x.y() - 0.5, x.z() - 0.5) - neck, std::abs(x.x() - 0.5) - 0.25);
      return std::min({a, b, bar});
    };
  };
  rls.initialize({{k, dumbbell(0.06)}});
  EXPECT_EQ(rearrange_regions(rls), 0);
  rls.initialize({{k, dumbbell(0.0)}});
  EXPECT_EQ(rearrange_regions(rls), 1);
  ASSERT_EQ(rls.region_count(), 3);
  EXPECT_EQ(rls.region(2).material, kFirstLiquid + 1);
  const int left = rls.sample(Vec3(0.3, 0.5, 0.5)).code, right = rls.sample(Vec3(0.7, 0.5, 0.5)).code;
  EXPECT_NE(left, right);
  EXPECT_EQ(std::min(left, right), 1);
  EXPECT_EQ(std::max(left, right), 2);
  EXPECT_NEAR(region_volume(rls, 1), region_volume(rls, 2), 0.01 * region_volume(rls, 1));
}

}  // namespace
}  // namespace meniscus::tracker

namespace meniscus::tracker {
namespace {

TEST(Rls, InitialisedFromAClosedMesh) {
  RegionalLevelSet rls(unit_box(), 1.0 / 48);
  const int k = rls.add_region(kFirstLiquid + 2);
  const SurfaceMesh ball = make_icosphere({0.45, 0.5, 0.55}, 0.25, 0.01, kFirstLiquid + 2);
  rls.initialize({}, {{k, ball.material_mesh(kFirstLiquid + 2)}});
  EXPECT_EQ(rls.sample(Vec3(0.45, 0.5, 0.55)).code, k);
  EXPECT_EQ(rls.sample(Vec3(0.9, 0.9, 0.9)).code, 0);
  EXPECT_NEAR(rls.sample(Vec3(0.45, 0.5, 0.85)).d, 0.05, 0.003);  // distance to the mesh
  EXPECT_NEAR(rls.sample(Vec3(0.45, 0.5, 0.75)).d, 0.05, 0.003);
  const double v = region_volume(rls, k), exact = sphere_volume(0.25);
  EXPECT_NEAR(v, exact, 0.02 * exact);
  EXPECT_GT(rls.grid().node_count(Srg::kFinest), 1000);
}

}  // namespace
}  // namespace meniscus::tracker

#include <tbb/global_control.h>

namespace meniscus::tracker {
namespace {

TEST(Rls, AdvectionDoesNotDependOnTheThreadCount) {
  auto run = [](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    RegionalLevelSet rls(unit_box(), 1.0 / 40);
    const int k = rls.add_region(kFirstLiquid);
    rls.initialize({{k, sphere({0.45, 0.5, 0.5}, 0.2)}});
    class Swirl final : public VelocityField {
     public:
      Vec3 at(const Vec3& x, double t) const override {
        return Vec3(std::sin(6 * x.y() + t), std::cos(5 * x.z()), std::sin(4 * x.x())) * 0.3;
      }
    } u;
    for (int i = 0; i < 6; ++i) advect_rls(rls, u, i * 0.02, 0.02, {RlsScheme::bfecc});
    redistance_rls(rls);
    return rls.values();
  };
  const auto one = run(1), two = run(2);
  for (int l = 0; l < Srg::kLevels; ++l) {
    ASSERT_EQ(one[l].size(), two[l].size());
    for (size_t i = 0; i < one[l].size(); ++i) ASSERT_EQ(one[l][i], two[l][i]) << "level " << l << " node " << i;
  }
}

// A pool filling the bottom of the lattice and pushed against a side wall: the walls close it,
// so its contour is a closed mesh (caps on the walls) of the pool's volume, before and after
// advection and redistancing.
TEST(Rls, ARegionAgainstTheWallsIsClosedThere) {
  RegionalLevelSet rls(unit_box(), 1.0 / 32);
  const int k = rls.add_region(kFirstLiquid);
  rls.initialize({{k, [](const Vec3& x) { return x.y() - 0.3; }}});  // no wall of its own
  auto closed_volume = [&] {
    const auto regions = contour_regions(rls);
    const auto rep = validate(as_surface(regions));
    EXPECT_TRUE(rep.ok()) << rep.first_defect();
    return rep.materials.empty() ? 0.0 : rep.materials[0].volume;
  };
  // Marching cubes cuts the box's edges by half a cell's square per length (9.2 of them here).
  EXPECT_NEAR(closed_volume(), 0.3 - 0.5 * 9.2 / (32.0 * 32.0), 0.001);
  class Slosh final : public VelocityField {  // along the floor towards +x, up the far wall
   public:
    Vec3 at(const Vec3& x, double) const override { return 0.4 * Vec3(x.y() * (1 - x.x()), 0.2 * x.x() * x.y(), 0); }
  } u;
  for (int i = 0; i < 8; ++i) advect_rls(rls, u, i * 0.05, 0.05, {RlsScheme::bfecc});
  redistance_rls(rls);
  EXPECT_NEAR(closed_volume(), 0.3, 0.03);
  EXPECT_EQ(rls.sample(Vec3(0.98, 0.02, 0.5)).code, k);  // still against the walls
}

}  // namespace
}  // namespace meniscus::tracker
