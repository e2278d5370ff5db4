// Sheet rupture (tracker/sheet_rupture): sheets thinner than the threshold are found by their
// rays, erased by the topology pass, and their liquid becomes droplets; thicker liquid is left
// as it was.
#include <gtest/gtest.h>

#include <map>

#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/sheet_rupture.hpp"
#include "tracker/surface_tracker.hpp"
#include "tracker/topology_pass.hpp"
#include "tracker/volume_ledger.hpp"

namespace meniscus::tracker {
namespace {

constexpr double kH = 1.0 / 64;
constexpr MaterialId kWater = kFirstLiquid, kOil = kFirstLiquid + 1;

// A ball of water 4h across, and beside it a sheet of oil 0.1 h thick and 10 h wide.
SurfaceMesh ball_and_sheet() {
  SurfaceMesh s = make_icosphere({0.3, 0.5, 0.5}, 4 * kH, 0.7 * kH, kWater);
  s.append(make_box({0.5, 0.42, 0.42}, {0.5 + 0.1 * kH, 0.58, 0.58}, 0.7 * kH, kOil));
  return s;
}

TEST(SheetRupture, FindsSheetsThinnerThanTheThresholdOnly) {
  const SurfaceMesh s = ball_and_sheet();
  const MarkedCells lattice(Vec3::Zero(), 2 * kH);
  const std::vector<Ijk> thin = thin_sheet_cells(s, lattice, 0.2 * kH);
  ASSERT_FALSE(thin.empty());
  for (const Ijk& c : thin) {
    EXPECT_EQ(c[0], lattice.cell_of({0.5, 0.5, 0.5})[0]) << "only the sheet's cells";
  }
  EXPECT_TRUE(thin_sheet_cells(s, lattice, 0.05 * kH).empty()) << "the sheet is thicker than 0.05 h";
  SurfaceMesh ball = make_icosphere({0.3, 0.5, 0.5}, 4 * kH, 0.7 * kH, kWater);
  EXPECT_TRUE(thin_sheet_cells(ball, lattice, 1.5 * kH).empty()) << "a ball 8 h across is no sheet";
}

TEST(SheetRupture, ThePassErasesTheSheetAndItsLiquidBecomesDroplets) {
  SurfaceMesh s = ball_and_sheet();
  const auto before = material_volumes(s);
  TopologyOptions options;
  options.rupture_thickness = 0.2;
  TopologyMemory memory;
  std::vector<RemovedPiece> droplets;
  const TopologyStats stats = resolve_topology(s, kH, options, {}, memory, nullptr, &droplets);
  ASSERT_TRUE(validate(s).ok()) << validate(s).first_defect();
  EXPECT_GE(stats.ruptured_sheets, 1);
  const auto after = material_volumes(s);
  EXPECT_NEAR(after.at(kWater), before.at(kWater), 1e-12) << "the ball is not touched";
  EXPECT_FALSE(after.count(kOil) && after.at(kOil) > 0.01 * before.at(kOil)) << "the sheet is gone";
  double shed = 0;
  for (const RemovedPiece& d : droplets) {
    EXPECT_EQ(d.material, kOil);
    EXPECT_GT(d.volume, 0);
    shed += d.volume;
  }
  const double left = after.count(kOil) ? after.at(kOil) : 0.0;
  EXPECT_NEAR(shed + left, before.at(kOil), 1e-9 * before.at(kOil)) << "what the sheet held, its droplets hold";
  EXPECT_NEAR(stats.ruptured_volume, shed, 1e-15);
  EXPECT_GT(droplets.size(), 4u) << "one droplet per 2h cell the sheet left, not one for all";
}

TEST(SheetRupture, TheTrackerBooksTheRuptureAndKeepsTheLiquidInParticles) {
  TrackerOptions options;
  options.h = kH;
  options.topology_options.rupture_thickness = 0.2;
  options.mesh_quality = false;
  SurfaceTracker tracker(ball_and_sheet(), std::nullopt, options);
  const auto before = tracker.liquid_volumes();
  tracker.resolve_topology();
  const auto after = tracker.liquid_volumes();
  EXPECT_NEAR(after.at(kOil), before.at(kOil), 1e-9 * before.at(kOil)) << "mesh plus particles";
  EXPECT_FALSE(tracker.particles().empty());
  const StageVolumes oil = tracker.take_volume_changes().at(kOil);
  EXPECT_LT(oil.rupture, -0.99 * before.at(kOil));
  EXPECT_NEAR(oil.topology, 0.0, 1e-9 * before.at(kOil)) << "the rupture is not booked as a loss of the pass";
}

TEST(SheetRupture, WithoutDropletsTheLiquidLeavesTheMeshAndIsBooked) {
  TrackerOptions options;
  options.h = kH;
  options.topology_options.rupture_thickness = 0.2;
  options.rupture_droplets = false;
  options.mesh_quality = false;
  SurfaceTracker tracker(ball_and_sheet(), std::nullopt, options);
  const double oil = tracker.liquid_volumes().at(kOil);
  tracker.resolve_topology();
  EXPECT_TRUE(tracker.particles().empty());
  const auto after = tracker.liquid_volumes();
  EXPECT_LT(after.count(kOil) ? after.at(kOil) : 0.0, 0.01 * oil);
  EXPECT_LT(tracker.take_volume_changes().at(kOil).rupture, -0.99 * oil);
}

TEST(SheetRupture, OffByDefault) {
  SurfaceMesh s = ball_and_sheet();
  const auto before = material_volumes(s);
  TopologyMemory memory;
  std::vector<RemovedPiece> droplets;
  resolve_topology(s, kH, TopologyOptions{}, {}, memory, nullptr, &droplets);
  EXPECT_TRUE(droplets.empty());
  EXPECT_NEAR(material_volumes(s).at(kOil), before.at(kOil), 1e-12);
}


// A sheet of water 0.3 h thick through an oil ball: where the two cross, the cell test marks
// the cells, and the flooded region erases the sheet in it; past TopologyOptions::shed_erased,
// the water it took becomes droplets, so that the pass keeps the water (mesh plus droplets).
SurfaceMesh sheet_through_ball() {
  SurfaceMesh s = make_icosphere({0.5, 0.5, 0.5}, 5 * kH, 0.7 * kH, kOil);
  s.append(make_box({0.5 + 0.85 * kH, 0.3, 0.3}, {0.5 + 1.15 * kH, 0.7, 0.7}, 0.7 * kH, kWater));
  return s;
}

TEST(SheetRupture, WhatAFloodedRegionErasesBecomesDroplets) {
  for (const double limit : {0.0, 0.001}) {
    SurfaceMesh s = sheet_through_ball();
    const auto before = material_volumes(s);
    TopologyOptions options;
    options.shed_erased = limit;
    options.tangled_on_h = false;  // else the h cells keep the sheet (tests/tracker/tangled_sheets_test.cpp)
    TopologyMemory memory;
    std::vector<RemovedPiece> droplets;
    const TopologyStats stats = resolve_topology(s, kH, options, {}, memory, nullptr, &droplets);
    ASSERT_TRUE(validate(s).ok()) << validate(s).first_defect();
    ASSERT_GT(stats.remesh.cells, 0);
    std::map<MaterialId, double> held = material_volumes(s);
    EXPECT_FALSE(held.count(kWater)) << "the sheet is erased";
    for (const RemovedPiece& d : droplets) held[d.material] += d.volume;
    if (limit == 0) {
      EXPECT_TRUE(droplets.empty());
      EXPECT_EQ(stats.shed_volume, 0.0);
      continue;
    }
    EXPECT_GT(droplets.size(), 20u) << "droplets all over the sheet, not one";
    for (const MaterialId m : {kWater, kOil}) {
      EXPECT_NEAR(held[m], before.at(m), 1e-9 * before.at(m)) << m << ": past the limit, every loss is droplets";
    }
    double shed = 0;
    for (const RemovedPiece& d : droplets) shed += d.volume;
    EXPECT_NEAR(stats.shed_volume, shed, 1e-15);
  }
}

TEST(SheetRupture, TwoOverlappingDropsMergeWithoutDroplets) {
  // The lens where they overlap was counted twice: merging it is no loss.
  SurfaceMesh s = make_icosphere({0.45, 0.5, 0.5}, 0.08, 0.7 * kH, kWater);
  s.append(make_icosphere({0.55, 0.5, 0.5}, 0.08, 0.7 * kH, kWater));
  const double before = material_volumes(s).at(kWater);
  TopologyMemory memory;
  std::vector<RemovedPiece> droplets;
  const TopologyStats stats = resolve_topology(s, kH, TopologyOptions{}, {}, memory, nullptr, &droplets);
  ASSERT_GT(stats.remesh.cells, 0);
  EXPECT_LT(material_volumes(s).at(kWater), 0.95 * before) << "the lens is gone";
  EXPECT_TRUE(droplets.empty());
}

}  // namespace
}  // namespace meniscus::tracker
