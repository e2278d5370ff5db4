// Mesh/RLS coupling in the topology pass (§5.3, §6.1): regions that meet their own liquid, and
// without keep_regions all that meet S, are contoured into it and leave the RLS; isolated
// regions stay, with L_R from S, and their exports do not overlap the liquid around them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "test_util.hpp"
#include "tracker/mesh_overlap.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/surface_tracker.hpp"
#include "tracker/winding_number.hpp"

namespace meniscus::tracker {
namespace {

constexpr double kH = 1.0 / 48;
constexpr MaterialId kWater = kFirstLiquid, kOil = kFirstLiquid + 1;

using testing::has_code;
using testing::sphere_volume;
using testing::unit_box;

// Water in a box from 0.2 to 0.8 in x and z and from 0.2 to `top` in y, as S (0.51: the top
// between two planes of nodes).
SurfaceMesh pool(double top) { return make_box({0.2, 0.2, 0.2}, {0.8, top, 0.8}, kH, kWater); }

RegionalLevelSet one_drop(MaterialId m, const Vec3& c, double r, int* code) {
  RegionalLevelSet rls(unit_box(), kH);
  *code = rls.add_region(m);
  rls.initialize({{*code, [c, r](const Vec3& x) { return (x - c).norm() - r; }}});
  return rls;
}

TrackerOptions options() {
  TrackerOptions o;
  o.h = kH;
  return o;
}

TEST(RegionCoupling, WaterDropTouchingMeshWaterMergesIntoIt) {
  const double r = 0.12, depth = 0.02;  // the drop dips a cap of one h into the pool
  int code = 0;
  SurfaceTracker tracker(pool(0.51), one_drop(kWater, {0.5, 0.51 + r - depth, 0.5}, r, &code), options());
  const TopologyStats st = tracker.resolve_topology(nullptr, 0.0);
  EXPECT_EQ(st.coupled_regions, 1);
  EXPECT_EQ(st.absorbed_regions, 1);
  EXPECT_FALSE(has_code(*tracker.rls(), code));
  const MeshReport rep = validate(tracker.mesh());
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  ASSERT_EQ(rep.materials.size(), 1u);
  EXPECT_EQ(rep.materials[0].component_volumes.size(), 1u);  // one body of water
  const double box = 0.6 * 0.31 * 0.6;
  const double cap = std::numbers::pi * depth * depth * (3 * r - depth) / 3;
  const double expected = box + sphere_volume(r) - cap;
  EXPECT_NEAR(rep.materials[0].volume, expected, 0.02 * expected);
  EXPECT_NEAR(rep.materials[0].volume - box, sphere_volume(r) - cap, 0.1 * sphere_volume(r));  // the drop's share
}

// Without keep_regions (tests/tracker/attached_regions_test.cpp has it on, the default).
TEST(RegionCoupling, OilDropThroughTheWaterSurfaceBecomesOilMeshAgainstWaterAndAir) {
  const double r = 0.1;
  int code = 0;
  TrackerOptions o = options();
  o.topology_options.keep_regions = false;
  SurfaceTracker tracker(pool(0.51), one_drop(kOil, {0.5, 0.51, 0.5}, r, &code), o);
  const TopologyStats st = tracker.resolve_topology(nullptr, 0.0);
  EXPECT_EQ(st.absorbed_regions, 1);
  EXPECT_FALSE(has_code(*tracker.rls(), code));
  const MeshReport rep = validate(tracker.mesh());
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  ASSERT_EQ(rep.materials.size(), 2u);
  const double water = rep.materials[0].volume, oil = rep.materials[1].volume;
  EXPECT_NEAR(oil, sphere_volume(r), 0.08 * sphere_volume(r));  // a sphere of 2.4 cells contoured on the 2h cells
  EXPECT_NEAR(water, 0.6 * 0.31 * 0.6 - 0.5 * sphere_volume(r), 0.03 * sphere_volume(r));
  // Oil above the surface (against air) and below it (against water).
  double lo = 1, hi = 0;
  for (int v = 0; v < tracker.mesh().vertex_count(); ++v) {
    if (tracker.mesh().vertex_materials()[v] != kOil) continue;
    lo = std::min(lo, tracker.mesh().positions()[v].y());
    hi = std::max(hi, tracker.mesh().positions()[v].y());
  }
  EXPECT_LT(lo, 0.51 - 2 * kH);
  EXPECT_GT(hi, 0.51 + 2 * kH);
  // The contact is one interface: the two liquids overlap by less than 0.1% of the oil.
  const MeshOverlap ov = measure_overlap(tracker.mesh(), unit_box(), kH, kH / 10);
  EXPECT_EQ(ov.deep, 0);
  EXPECT_LT(ov.volume, 1e-3 * oil);
}

// An upward current in a column around x = z = 0.5 that dies out above y = 0.5: it lifts an
// RLS bubble into the surface of the pool, which stays where it is.
struct ColumnLift final : VelocityField {
  Vec3 at(const Vec3& x, double) const override {
    const double r = std::hypot(x.x() - 0.5, x.z() - 0.5) / 0.2, w = r < 1 ? (1 - r) * (1 - r) : 0.0;
    const double s = std::clamp((0.62 - x.y()) / 0.12, 0.0, 1.0);
    return Vec3(0, 0.4 * w * s, 0);
  }
};

struct BubbleRun {
  bool region_left = false;
  double region_top = 0;  ///< the highest node of the bubble
  /// At that node: the winding number of S's water, and of the exported water (S+ with the
  /// bubble's cavity).
  double s_water = 0, exported_water = 0;
  MeshReport report;
  int film_droplets = 0;
  double droplets_above = 0;  ///< the share of the particles above the pool's first surface
};

// An air bubble (r = 0.08) below the pool's surface, lifted into it for 14 frames.
BubbleRun lift_bubble(bool wrapping, double lifetime) {
  int code = 0;
  TrackerOptions o = options();
  o.wrapping = wrapping;
  o.wrap_lifetime = lifetime;
  SurfaceTracker t(pool(0.51), one_drop(kAir, {0.5, 0.36, 0.5}, 0.08, &code), o);
  const ColumnLift lift;
  const double dt = 1.0 / 24;
  BubbleRun run;
  for (int f = 0; f < 14; ++f) {
    t.advance(lift, f * dt, dt);
    t.resolve_topology(&lift, (f + 1) * dt);
    t.improve_and_convert(&lift, (f + 1) * dt);
    run.film_droplets += t.take_particle_stats().film_droplets;
  }
  for (const Particle& p : t.particles()) {
    EXPECT_EQ(p.material, kWater);
    run.droplets_above += p.position.y() > 0.51;
  }
  if (!t.particles().empty()) run.droplets_above /= static_cast<double>(t.particles().size());
  run.region_left = has_code(*t.rls(), code);
  run.report = validate(t.mesh());
  const Srg& g = t.rls()->grid();
  Vec3 top = Vec3::Zero();
  for (int i = 0; i < g.node_count(Srg::kFinest); ++i) {
    if (t.rls()->values()[Srg::kFinest][i].code == code && g.node_position(Srg::kFinest, i).y() > top.y()) {
      top = g.node_position(Srg::kFinest, i);
    }
  }
  run.region_top = top.y();
  const MaterialMesh s_water = t.mesh().material_mesh(kWater);
  run.s_water = winding_number(s_water.positions, s_water.triangles, top);
  for (const MaterialMesh& m : t.extract().materials) {
    if (m.material == kWater) run.exported_water = winding_number(m.positions, m.triangles, top);
  }
  return run;
}

TEST(RegionCoupling, InWrappingModeABubbleAtTheSurfaceKeepsAWaterFilmUntilItsLifetime) {
  const BubbleRun wrapped = lift_bubble(true, 0.0);
  ASSERT_TRUE(wrapped.region_left) << "the bubble persists";
  EXPECT_TRUE(wrapped.report.ok()) << wrapped.report.first_defect();
  EXPECT_GT(wrapped.region_top, 0.51 + kH) << "it stands above the pool's surface";
  EXPECT_GT(wrapped.s_water, 0.5) << "S's water wraps it: a film over the bubble";
  EXPECT_LT(wrapped.exported_water, 0.5) << "and the export has the bubble as a cavity of the water";

  const BubbleRun open = lift_bubble(false, 0.0);
  EXPECT_FALSE(open.region_left) << "without wrapping it is contoured into S: it ruptures";
  EXPECT_TRUE(open.report.ok()) << open.report.first_defect();

  EXPECT_EQ(wrapped.film_droplets, 0);
  EXPECT_EQ(open.film_droplets, 0) << "no film had formed";

  const BubbleRun aged = lift_bubble(true, 0.1);
  EXPECT_FALSE(aged.region_left) << "a film older than its lifetime ruptures";
  EXPECT_GT(aged.film_droplets, 10) << "and sheds droplets where the cap was";
  EXPECT_GT(aged.droplets_above, 0.8) << "most of them above the pool's surface, on the cap";
}

TEST(RegionCoupling, RegionsAwayFromSStayAndTakeTheirEtherFromS) {
  const double r = 0.08;
  RegionalLevelSet rls(unit_box(), kH);
  const int inside = rls.add_region(kOil), above = rls.add_region(kOil);
  const Vec3 c_in(0.5, 0.4, 0.5), c_up(0.5, 0.75, 0.5);
  rls.initialize({{inside, [&](const Vec3& x) { return (x - c_in).norm() - r; }},
                  {above, [&](const Vec3& x) { return (x - c_up).norm() - r; }}});
  SurfaceTracker tracker(make_box({0.2, 0.1, 0.2}, {0.8, 0.62, 0.8}, kH, kWater), std::move(rls), options());
  const int triangles = tracker.mesh().triangle_count();
  const TopologyStats st = tracker.resolve_topology(nullptr, 0.0);
  tracker.improve_and_convert();
  EXPECT_EQ(st.coupled_regions, 0);
  EXPECT_EQ(st.absorbed_regions, 0);
  EXPECT_EQ(tracker.mesh().triangle_count(), triangles);
  ASSERT_TRUE(has_code(*tracker.rls(), inside));
  EXPECT_EQ(tracker.rls()->region(inside).adjacent, std::vector<MaterialId>{kWater});
  EXPECT_EQ(tracker.rls()->region(above).adjacent, std::vector<MaterialId>{kAir});
  // The export: water with a cavity where the oil inside is, oil closed, no overlap.
  const FrameSurfaces frame = tracker.extract();
  ASSERT_EQ(frame.materials.size(), 2u);
  const double water = enclosed_volume(frame.materials[0].positions, frame.materials[0].triangles);
  const double oil = enclosed_volume(frame.materials[1].positions, frame.materials[1].triangles);
  EXPECT_NEAR(oil, 2 * sphere_volume(r), 0.16 * sphere_volume(r));  // two spheres of 3.8 h contoured on h cells
  EXPECT_NEAR(water, 0.6 * 0.52 * 0.6 - 0.5 * oil, 1e-3 * sphere_volume(r));  // the cavity is the contour
  // What volume control measures is what the exports hold.
  const auto volumes = tracker.liquid_volumes();
  EXPECT_NEAR(volumes.at(kWater), water, 1e-12);
  EXPECT_NEAR(volumes.at(kOil), oil, 1e-12);
}

// Type-2 remeshing (§6.1, Alg. 3): a region that meets S is contoured on the h cells, at the
// RLS's own resolution, so a small oil drop at the water's surface keeps the shape and volume
// its region had; on the 2h cells (as the tracker did before) it comes out coarse and smaller.
struct Contoured {
  TopologyStats stats;
  MeshReport report;
  double region = 0;     ///< the oil's volume before, as the region's own contour holds it
  double oil = 0;        ///< the oil's volume in S after
  double longest = 0;    ///< the longest edge of the oil's triangles, in h
  double overlap = 0;    ///< of water and oil
};

Contoured contour_drop(bool on_h, double r) {
  int code = 0;
  TrackerOptions o = options();
  o.topology_options.type2_on_h = on_h;
  o.topology_options.keep_regions = false;  // contoured into S, to compare with the 2h cells
  SurfaceTracker tracker(pool(0.51), one_drop(kOil, {0.5, 0.5, 0.5}, r, &code), o);
  Contoured out;
  out.region = tracker.liquid_volumes().at(kOil);
  out.stats = tracker.resolve_topology(nullptr, 0.0);
  out.report = validate(tracker.mesh());
  const MaterialMesh oil = tracker.mesh().material_mesh(kOil);
  out.oil = enclosed_volume(oil.positions, oil.triangles);
  for (const auto& t : oil.triangles) {
    for (int k = 0; k < 3; ++k) out.longest = std::max(out.longest, (oil.positions[t[k]] - oil.positions[t[(k + 1) % 3]]).norm() / kH);
  }
  out.overlap = measure_overlap(tracker.mesh(), unit_box(), kH, kH / 10).volume;
  return out;
}

TEST(RegionCoupling, TypeTwoContoursTheRegionOnTheHCells) {
  const double r = 3.2 * kH;
  const Contoured fine = contour_drop(true, r), coarse = contour_drop(false, r);
  for (const Contoured* c : {&fine, &coarse}) {
    ASSERT_TRUE(c->report.ok()) << c->report.first_defect();
    EXPECT_EQ(c->stats.absorbed_regions, 1);
    EXPECT_LT(c->overlap, 1e-3 * sphere_volume(r));
  }
  EXPECT_GT(fine.stats.type2_cells, 0);
  EXPECT_EQ(coarse.stats.type2_cells, 0);
  const double v = sphere_volume(r);
  std::printf("oil drop r = 3.2 h, region contour %.2f%% of the sphere; after the pass %.2f%% on h cells, %.2f%% on 2h "
              "cells; longest edge %.2f h and %.2f h\n",
              100 * fine.region / v, 100 * fine.oil / v, 100 * coarse.oil / v, fine.longest, coarse.longest);
  // S takes the region's own contour (the paper: the constructed meshes are consistent with
  // the RLS isosurfaces), which the 2h cells cannot hold.
  EXPECT_NEAR(fine.oil, fine.region, 0.01 * fine.region);
  EXPECT_LT(std::abs(fine.oil - fine.region), 0.2 * std::abs(coarse.oil - coarse.region));
  EXPECT_LT(fine.longest, 2.0);  // marching cubes on h cells (on 2h cells: up to 2.8 h)
}

// A region against a container's wall (§3.3 Eq. 5: L_R holds what touches the region): an oil
// drop in a pool, pressed against the solid wall x < 0.3, has solid and water in its ether. The
// water's export keeps the drop's cavity (the wall is no liquid to carve), so the two exports do
// not overlap, and the drop, mostly in water, stays a region.
TEST(RegionCoupling, ARegionAgainstASolidWallHasTheSolidInItsEther) {
  const double r = 0.08;
  RegionalLevelSet rls(unit_box(), kH);
  const int code = rls.add_region(kOil);
  const Vec3 c(0.3 + r - kH, 0.4, 0.5);  // a cap of one h inside the wall
  rls.initialize({{code, [&](const Vec3& x) { return (x - c).norm() - r; }}});
  TrackerOptions o = options();
  o.interconversion.enabled = true;
  SurfaceTracker tracker(make_box({0.2, 0.1, 0.2}, {0.8, 0.62, 0.8}, kH, kWater), std::move(rls), o);
  tracker.set_particle_solids([](const Vec3& x) { return x.x() - 0.3; }, [](const Vec3&) { return Vec3(1, 0, 0); });
  tracker.resolve_topology(nullptr, 0.0);
  tracker.improve_and_convert();
  ASSERT_TRUE(has_code(*tracker.rls(), code)) << "a drop mostly in water stays a region";
  EXPECT_EQ(tracker.rls()->region(code).adjacent, (std::vector<MaterialId>{kSolid, kWater}));
  const FrameSurfaces frame = tracker.extract();
  ASSERT_EQ(frame.materials.size(), 2u);
  const SurfaceMesh both = frame.as_mesh();
  ASSERT_TRUE(validate(both).ok()) << validate(both).first_defect();
  const double oil = enclosed_volume(frame.materials[1].positions, frame.materials[1].triangles);
  EXPECT_NEAR(oil, sphere_volume(r), 0.1 * sphere_volume(r));
  EXPECT_LT(measure_overlap(both, unit_box(), kH, kH / 10).volume, 1e-3 * oil);
}

}  // namespace
}  // namespace meniscus::tracker
