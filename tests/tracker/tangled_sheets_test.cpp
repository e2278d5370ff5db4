// Tangled interior sheets (tracker/tangled_sheets, paper §3.2): found by their rays, spread
// over one-rings, and contoured on the h cells by the topology pass, which keeps layers that
// the 2h cells erase.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "tracker/mesh_overlap.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/tangled_sheets.hpp"
#include "tracker/topology_pass.hpp"
#include "tracker/volume_ledger.hpp"

namespace meniscus::tracker {
namespace {

constexpr double kH = 1.0 / 64;
// The stacks' sides, off the 2h nodes' planes.
constexpr double kSide0 = 0.5 - 5.7 * kH, kSide1 = 0.5 + 6.3 * kH;
constexpr MaterialId kWater = kFirstLiquid, kOil = kFirstLiquid + 1, kSyrup = kFirstLiquid + 2;

// Layers of `thickness` h stacked along z from just above z = 0.5, 12 h wide, each material of
// `materials` in turn; neighbours share their faces (coincident twins).
SurfaceMesh layers(const std::vector<MaterialId>& materials, double thickness, double gap = 0.0) {
  SurfaceMesh s;
  double z = 0.5 + 0.1 * kH;
  for (const MaterialId m : materials) {
    s.append(make_box({kSide0, kSide0, z}, {kSide1, kSide1, z + thickness * kH}, 0.7 * kH, m));
    z += (thickness + gap) * kH;
  }
  return s;
}

// The same inside a box of syrup 6 h thick all round, its cavity the stack's box (its top and
// bottom faces coincide with the stack's), so that the stack is away from air.
SurfaceMesh in_syrup(SurfaceMesh s, double height) {
  const Vec3 lo(kSide0, kSide0, 0.5 + 0.1 * kH), hi(kSide1, kSide1, 0.5 + (0.1 + height) * kH);
  s.append(make_box(lo - Vec3::Constant(6 * kH), hi + Vec3::Constant(6 * kH), 0.7 * kH, kSyrup));
  s.append(make_box(lo, hi, 0.7 * kH, kSyrup), /*reversed=*/true);
  return s;
}

int vertices_in(const std::vector<std::vector<int>>& sheets) {
  int n = 0;
  for (const auto& sheet : sheets) n += static_cast<int>(sheet.size());
  return n;
}

TEST(TangledSheets, ThreeThinLayersOfTwoLiquidsPressedTogetherAreOne) {
  const SurfaceMesh s = in_syrup(layers({kWater, kOil, kWater}, 1.2), 3.6);
  const auto sheets = tangled_sheets(s, kH, {});
  ASSERT_FALSE(sheets.empty());
  EXPECT_GT(vertices_in(sheets), layers({kWater, kOil, kWater}, 1.2).vertex_count() / 2)
      << "the spread reaches most of the stack";
  const auto cells = sheet_cells(s, sheets, MarkedCells(Vec3::Zero(), 2 * kH));
  EXPECT_FALSE(cells.empty());
  EXPECT_TRUE(std::is_sorted(cells.begin(), cells.end()));
}

TEST(TangledSheets, OneThinSheetInAnotherLiquidIsNot) {
  // One interface within reach of the sheet's vertices, and the thick oil is far from its axis.
  SurfaceMesh s = make_box({0.5 - 6 * kH, 0.5 - 6 * kH, 0.5 - 6 * kH}, {0.5 + 6 * kH, 0.5 + 6 * kH, 0.5}, 0.7 * kH, kOil);
  s.append(make_box({0.5 - 6 * kH, 0.5 - 6 * kH, 0.5}, {0.5 + 6 * kH, 0.5 + 6 * kH, 0.5 + 1.2 * kH}, 0.7 * kH, kWater));
  s.append(make_box({0.5 - 6 * kH, 0.5 - 6 * kH, 0.5 + 1.2 * kH}, {0.5 + 6 * kH, 0.5 + 6 * kH, 0.5 + 7.2 * kH}, 0.7 * kH,
                    kOil));
  EXPECT_TRUE(tangled_sheets(s, kH, {}).empty());
}

TEST(TangledSheets, AFoldOfOneLiquidInAirIsNot) {
  // Five interfaces within reach, but of one material: a free surface, which meshes keep sharp.
  EXPECT_TRUE(tangled_sheets(layers({kWater, kWater, kWater}, 1.0, 0.4), kH, {}).empty());
}

TEST(TangledSheets, AThickBallIsNot) {
  SurfaceMesh s = make_icosphere({0.5, 0.5, 0.5}, 8 * kH, 0.7 * kH, kWater);
  s.append(make_icosphere({0.5, 0.5, 0.5 + 16.5 * kH}, 8 * kH, 0.7 * kH, kOil));
  EXPECT_TRUE(tangled_sheets(s, kH, {}).empty());
}

TEST(TangledSheets, TheSpreadStopsAtTheLimit) {
  TangledSheetOptions options;
  options.max_vertices = 50;
  const auto sheets = tangled_sheets(in_syrup(layers({kWater, kOil, kWater}, 1.2), 3.6), kH, options);
  ASSERT_GT(sheets.size(), 1u);
  for (const auto& sheet : sheets) EXPECT_LE(sheet.size(), 50u);
}

// Water, oil and water, 1.2 h, 1.8 h and 1.2 h, the oil pressed 0.3 h into each water layer
// (the penetration state §3.2 speaks of), so the cell test marks the whole stack; in syrup.
SurfaceMesh pressed_layers(bool syrup = true) {
  const auto slab = [](double from, double to, MaterialId m) {
    const double z0 = 0.5 + 0.1 * kH;
    return make_box({kSide0, kSide0, z0 + from * kH}, {kSide1, kSide1, z0 + to * kH}, 0.7 * kH, m);
  };
  SurfaceMesh s = slab(0.0, 1.2, kWater);
  s.append(slab(0.9, 2.7, kOil));
  s.append(slab(2.4, 3.6, kWater));
  return syrup ? in_syrup(s, 3.6) : s;
}

TEST(TangledSheets, ThePassContoursThemOnTheHCellsAndKeepsTheLayers) {
  std::map<bool, std::map<MaterialId, double>> kept;
  const double slab = 144 * kH * kH * kH;  // a layer of the stack 1 h thick
  for (const bool on_h : {false, true}) {
    SurfaceMesh s = pressed_layers();
    TopologyOptions options;
    options.tangled_on_h = on_h;
    options.shed_erased = 0;  // what is erased is gone, not droplets
    TopologyMemory memory;
    const TopologyStats stats = resolve_topology(s, kH, options, {}, memory, nullptr, nullptr);
    ASSERT_TRUE(validate(s).ok()) << validate(s).first_defect();
    ASSERT_GT(stats.remesh.cells, 0);
    EXPECT_EQ(stats.tangled_type2_cells > 0, on_h);
    const auto after = material_volumes(s);
    // Of the 3.6 h of the stack, the contact of the oil with each water layer splits the 0.3 h
    // overlap: 1.05 h of water each and 1.5 h of oil.
    kept[on_h][kWater] = after.count(kWater) ? after.at(kWater) / (2.1 * slab) : 0.0;
    kept[on_h][kOil] = after.count(kOil) ? after.at(kOil) / (1.5 * slab) : 0.0;
    EXPECT_EQ(measure_overlap(s, {Vec3::Constant(0.3), Vec3::Constant(0.7)}, kH, kH / 10).deep, 0);
    std::printf("pressed layers on the %s cells: water %.1f%%, oil %.1f%%\n", on_h ? "h" : "2h", 100 * kept[on_h][kWater],
                100 * kept[on_h][kOil]);
  }
  // The overlap is resolved node by node at h. d_S at a node there also reads the faces buried
  // in the other liquid, which moves even the free faces by up to 0.15 h (15% of the stack).
  for (const MaterialId m : {kWater, kOil}) EXPECT_GT(kept[true][m], 0.75) << m;
  EXPECT_GT(2.1 * kept[true][kWater] + 1.5 * kept[true][kOil], 0.8 * 3.6) << "of the stack's 3.6 h";
  EXPECT_LT(kept[false][kWater], 0.1) << "the 2h cells erase both water layers";
}

TEST(TangledSheets, NearAirOffThePassLeavesThemToTheMeshWhereAirIsNear) {
  // The same stack in air: its free surfaces are within reach. The paper's rule (§3.2: meshes
  // keep free surfaces sharp) leaves it on the 2h cells; near_air, the default, does not.
  for (const bool near_air : {false, true}) {
    SurfaceMesh s = pressed_layers(/*syrup=*/false);
    TopologyOptions options;
    options.tangled.near_air = near_air;
    TopologyMemory memory;
    const TopologyStats stats = resolve_topology(s, kH, options, {}, memory, nullptr, nullptr);
    ASSERT_GT(stats.remesh.cells, 0);
    EXPECT_EQ(stats.tangled_type2_cells > 0, near_air);
    ASSERT_TRUE(validate(s).ok()) << validate(s).first_defect();
  }
}

}  // namespace
}  // namespace meniscus::tracker
