// Mesh/RLS interconversion (§3.2, §7): small smooth blocks trapped in a liquid, and air pockets,
// become RLS regions without a volume jump; large regions, and regions wrapped by air, become
// mesh again.
#include <gtest/gtest.h>

#include "test_util.hpp"

#include <cmath>

#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/regional_level_set.hpp"
#include "tracker/rls_contour.hpp"
#include "tracker/rls_to_mesh.hpp"
#include "tracker/surface_tracker.hpp"

namespace meniscus::tracker {
namespace {

constexpr double kH = 1.0 / 48;
constexpr MaterialId kWater = kFirstLiquid, kOil = kFirstLiquid + 1;

using testing::unit_box;

TrackerOptions converting() {
  TrackerOptions o;
  o.h = kH;
  o.interconversion.enabled = true;
  o.rls_domain = unit_box();
  return o;
}

// A water tank with a drop of `inside` (air: a bubble) of radius r at c, as S holds it: the
// drop's closed mesh and its coincident cavity in the water.
SurfaceMesh tank_with_drop(MaterialId inside, const Vec3& c, double r) {
  SurfaceMesh s = make_box({0.15, 0.15, 0.15}, {0.85, 0.75, 0.85}, kH, kWater);
  const SurfaceMesh drop = make_icosphere(c, r, kH, inside == kAir ? kOil : inside);
  if (inside != kAir) s.append(drop);
  s.append(drop, true, kWater);
  return s;
}

int regions_with_nodes(const RegionalLevelSet& rls) {
  int n = 0;
  for (const RegionMesh& r : contour_regions(rls)) n += !r.mesh.triangles.empty();
  return n;
}

double sphere_volume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

TEST(Interconversion, FeatureSizeIsTheThicknessOfSmoothBlocksAndSmallForSheets) {
  const MaterialMesh ball = make_icosphere({0.5, 0.5, 0.5}, 5 * kH, 0.5 * kH, kOil).material_mesh(kOil);
  EXPECT_NEAR(feature_size(ball, kH), 10 * kH, 1.0 * kH) << "F is the diameter of a ball";
  const MaterialMesh sheet = make_box({0.2, 0.2, 0.5}, {0.8, 0.8, 0.5 + 1.5 * kH}, 0.5 * kH, kOil).material_mesh(kOil);
  EXPECT_LT(feature_size(sheet, kH), 4 * kH) << "a sheet 1.5 h thick is no smooth block";
}

TEST(Interconversion, FindsTrappedDropsAndPocketsButNotLargeOrExposedOnes) {
  InterconversionOptions o;
  o.enabled = true;
  const auto drop = find_rls_blocks(tank_with_drop(kOil, {0.5, 0.45, 0.5}, 0.1), kH, o);
  ASSERT_EQ(drop.size(), 1u);
  EXPECT_EQ(drop[0].mesh.material, kOil);
  EXPECT_EQ(drop[0].around, kWater);
  EXPECT_EQ(drop[0].components.size(), 2u) << "the drop and its cavity";
  EXPECT_NEAR(drop[0].volume, sphere_volume(0.1), 0.03 * sphere_volume(0.1));

  const auto bubble = find_rls_blocks(tank_with_drop(kAir, {0.5, 0.45, 0.5}, 0.1), kH, o);
  ASSERT_EQ(bubble.size(), 1u);
  EXPECT_EQ(bubble[0].mesh.material, kAir);
  EXPECT_EQ(bubble[0].around, kWater);
  EXPECT_GT(enclosed_volume(bubble[0].mesh.positions, bubble[0].mesh.triangles), 0) << "outward for the air";

  EXPECT_TRUE(find_rls_blocks(tank_with_drop(kOil, {0.5, 0.45, 0.5}, 0.2), kH, o).empty()) << "(10h)^3 < V";
  SurfaceMesh free_drop = make_icosphere({0.5, 0.5, 0.5}, 0.1, kH, kOil);  // in air: no cavity
  EXPECT_TRUE(find_rls_blocks(free_drop, kH, o).empty());
  o.enabled = false;
  EXPECT_TRUE(find_rls_blocks(tank_with_drop(kOil, {0.5, 0.45, 0.5}, 0.1), kH, o).empty());
}

TEST(Interconversion, WithNearSetABlockBesideTheRestOfSStaysMeshAndARegionBesideSBecomesMesh) {
  InterconversionOptions o;
  o.enabled = true;
  o.near = 6;
  // 3 h from the tank's floor: within 1.5 near of what stays in S.
  const SurfaceMesh low = tank_with_drop(kOil, {0.5, 0.15 + 0.1 + 3 * kH, 0.5}, 0.1);
  EXPECT_TRUE(find_rls_blocks(low, kH, o).empty());
  EXPECT_EQ(find_rls_blocks(tank_with_drop(kOil, {0.5, 0.45, 0.5}, 0.1), kH, o).size(), 1u) << "10 h clear";
  o.near = 0;
  EXPECT_EQ(find_rls_blocks(low, kH, o).size(), 1u);

  RegionalLevelSet rls(unit_box(), kH);
  rls.initialize({{rls.add_region(kOil), [](const Vec3& x) { return (x - Vec3(0.5, 0.15 + 0.1 + 3 * kH, 0.5)).norm() - 0.1; }}});
  SurfaceMesh tank = make_box({0.15, 0.15, 0.15}, {0.85, 0.75, 0.85}, kH, kWater);
  const auto water = [](const Vec3&) { return kWater; };
  o.near = 6;
  EXPECT_EQ(regions_to_mesh(rls, contour_regions(rls), {}, tank, kH, o, water), std::vector<int>{1}) << "4 h from the floor";
  EXPECT_FALSE(tank.material_mesh(kOil).triangles.empty());
}

// Every exported material mesh closed and manifold.
void expect_closed_exports(const SurfaceTracker& t) {
  for (const MaterialMesh& m : t.extract().materials) {
    SurfaceMesh s;
    s.append(m);
    const auto report = validate(s);
    EXPECT_TRUE(report.ok()) << "material " << m.material << ": " << report.first_defect();
  }
}

TEST(Interconversion, ATrappedOilDropBecomesARegionWithoutAVolumeJump) {
  SurfaceTracker t(tank_with_drop(kOil, {0.5, 0.45, 0.5}, 0.1), std::nullopt, converting());
  t.resolve_topology();
  t.improve_and_convert();  // the quality pass, then the conversion
  const auto before = t.liquid_volumes();
  ASSERT_TRUE(t.rls().has_value());
  ASSERT_EQ(t.rls()->region_count(), 2) << "one oil region";
  EXPECT_EQ(t.rls()->region(1).material, kOil);
  EXPECT_EQ(t.rls()->region(1).adjacent, std::vector<MaterialId>{kWater});
  EXPECT_TRUE(t.mesh().material_mesh(kOil).triangles.empty()) << "the drop left S";
  EXPECT_NEAR(before.at(kOil), sphere_volume(0.1), 0.02 * sphere_volume(0.1));
  const auto change = t.take_volume_changes();
  EXPECT_LT(change.at(kOil).conversion, -0.9 * sphere_volume(0.1)) << "booked as handed over, not lost";
  EXPECT_EQ(t.take_conversion_stats().to_rls, 1);
  expect_closed_exports(t);
  // It stays a region: small, and wrapped by water.
  t.resolve_topology();
  t.improve_and_convert();
  EXPECT_EQ(t.rls()->region_count(), 2);
  EXPECT_EQ(t.take_conversion_stats().to_mesh, 0);
  const auto after = t.liquid_volumes();
  EXPECT_NEAR(after.at(kOil), before.at(kOil), 0.005 * before.at(kOil));
  EXPECT_NEAR(after.at(kWater), before.at(kWater), 0.005 * before.at(kWater));
}

TEST(Interconversion, TheVolumeJumpAtTheConversionIsBelowHalfAPercent) {
  TrackerOptions o = converting();
  o.mesh_quality = false;  // only the conversion changes anything
  SurfaceTracker t(tank_with_drop(kOil, {0.5, 0.45, 0.5}, 0.1), std::nullopt, o);
  const auto mesh = t.liquid_volumes();
  t.resolve_topology();
  t.improve_and_convert();
  ASSERT_EQ(t.rls()->region_count(), 2);
  const auto region = t.liquid_volumes();
  EXPECT_NEAR(region.at(kOil), mesh.at(kOil), 0.005 * mesh.at(kOil));
  EXPECT_NEAR(region.at(kWater), mesh.at(kWater), 0.005 * mesh.at(kWater));
  expect_closed_exports(t);
}

TEST(Interconversion, AnAirPocketBecomesABubbleRegion) {
  SurfaceTracker t(tank_with_drop(kAir, {0.5, 0.45, 0.5}, 0.1), std::nullopt, converting());
  const double water = t.liquid_volumes().at(kWater);
  t.resolve_topology();
  t.improve_and_convert();
  ASSERT_TRUE(t.rls().has_value());
  ASSERT_EQ(t.rls()->region_count(), 2);
  EXPECT_EQ(t.rls()->region(1).material, kAir);
  EXPECT_EQ(t.mesh().triangle_count(), make_box({0.15, 0.15, 0.15}, {0.85, 0.75, 0.85}, kH, kWater).triangle_count())
      << "only the tank is left in S";
  EXPECT_NEAR(t.liquid_volumes().at(kWater), water, 0.005 * water) << "the bubble is the water's cavity";
  EXPECT_EQ(t.liquid_volumes().count(kAir), 0u);
  for (const MaterialMesh& m : t.extract().materials) EXPECT_NE(m.material, kAir) << "air is not exported";
  expect_closed_exports(t);
}

TEST(Interconversion, ALargeRegionAndARegionInAirBecomeMesh) {
  RegionalLevelSet rls(unit_box(), kH);
  const int big = rls.add_region(kOil), falling = rls.add_region(kWater);
  auto ball = [](Vec3 c, double r) { return [c, r](const Vec3& x) { return (x - c).norm() - r; }; };
  rls.initialize({{big, ball({0.5, 0.45, 0.5}, 0.2)}, {falling, ball({0.5, 0.88, 0.5}, 0.05)}});
  // The big oil region sits inside a mesh water tank (its L_R comes from the pass: water); the
  // small water region falls through the air above it.
  SurfaceMesh tank = make_box({0.15, 0.15, 0.15}, {0.85, 0.75, 0.85}, kH, kWater);
  TrackerOptions o = converting();
  o.mesh_quality = false;
  o.rls_redistance = false;  // the conversion alone
  SurfaceTracker t(tank, std::move(rls), o);
  const auto before = t.liquid_volumes();
  t.resolve_topology();
  t.improve_and_convert();
  EXPECT_EQ(regions_with_nodes(*t.rls()), 0) << "both left the RLS";
  EXPECT_EQ(t.take_conversion_stats().to_mesh, 2);
  const auto after = t.liquid_volumes();
  EXPECT_NEAR(after.at(kOil), before.at(kOil), 0.005 * before.at(kOil));
  EXPECT_NEAR(after.at(kWater), before.at(kWater), 0.005 * before.at(kWater));
  EXPECT_FALSE(t.mesh().material_mesh(kOil).triangles.empty());
  expect_closed_exports(t);

  // With conversion off nothing moves.
  RegionalLevelSet again(unit_box(), kH);
  again.initialize({{again.add_region(kOil), ball({0.5, 0.45, 0.5}, 0.2)}});
  TrackerOptions off;
  off.h = kH;
  SurfaceTracker kept(tank, std::move(again), off);
  kept.resolve_topology();
  kept.improve_and_convert();
  EXPECT_EQ(regions_with_nodes(*kept.rls()), 1);
}

}  // namespace
}  // namespace meniscus::tracker
