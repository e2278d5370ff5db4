// SRG: band refinement covers a sphere's interface and nothing far away; sampling is exact for
// linear fields across levels; absent fine nodes fall back to coarser levels.
#include <gtest/gtest.h>

#include "test_util.hpp"

#include <cmath>
#include <cstdio>
#include <random>
#include <tuple>

#include "tracker/regional_level_set.hpp"
#include "tracker/srg.hpp"

namespace meniscus::tracker {
namespace {

using testing::unit_box;

double sphere_sdf(const Vec3& x) { return (x - Vec3(0.5, 0.5, 0.5)).norm() - 0.25; }

TEST(Srg, BandCoversTheSphereAndNothingFarFromIt) {
  RegionalLevelSet rls(unit_box(), 1.0 / 64);
  const int code = rls.add_region(kFirstLiquid);
  rls.initialize({{code, sphere_sdf}});
  const Srg& g = rls.grid();
  EXPECT_EQ(g.cells()[0], 16);
  int refined = 0;
  for (int c = 0; c < g.cell_count(); ++c) {
    const Ijk cc = g.cell_coord(c);
    const Vec3 centre = g.origin() + g.spacing(0) * Vec3(cc[0] + 0.5, cc[1] + 0.5, cc[2] + 0.5);
    const double dist = std::abs(sphere_sdf(centre));
    const double half_diag = 0.5 * std::sqrt(3.0) * g.spacing(0);
    if (dist < half_diag) {
      EXPECT_EQ(g.cell_level(c), 2) << "interface cell not refined";
    }
    if (dist > 3 * g.h() + 2 * half_diag + std::sqrt(3.0) * g.spacing(0)) {
      EXPECT_EQ(g.cell_level(c), 0) << "far cell refined";
    }
    refined += g.cell_level(c) == 2;
  }
  EXPECT_GT(refined, 50);
  EXPECT_LT(refined, g.cell_count() / 2);
  // Every h node near the interface exists.
  for (double a = 0; a < 6.28; a += 0.1) {
    const Vec3 p = Vec3(0.5, 0.5, 0.5) + 0.25 * Vec3(std::cos(a), std::sin(a), 0);
    EXPECT_EQ(g.locate(p).level, 2);
  }
}

TEST(Srg, TrilinearSamplingReproducesLinearFieldsAcrossLevels) {
  Srg g(unit_box(), 1.0 / 32);
  std::vector<std::uint8_t> level(g.cell_count(), 0);
  for (int c = 0; c < g.cell_count(); ++c) level[c] = g.cell_coord(c)[0] % 3;  // stripes of 0, 1, 2
  g.refine(level);
  auto f = [](const Vec3& x) { return 0.3 + 2 * x.x() - 1.5 * x.y() + 0.25 * x.z(); };
  std::array<std::vector<double>, Srg::kLevels> vals;
  for (int l = 0; l < Srg::kLevels; ++l) {
    for (int i = 0; i < g.node_count(l); ++i) vals[l].push_back(f(g.node_position(l, i)));
  }
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  std::array<int, 3> levels_seen{};
  for (int i = 0; i < 2000; ++i) {
    const Vec3 x(u(rng), u(rng), u(rng));
    const Srg::Stencil s = g.locate(x);
    double v = 0, wsum = 0;
    for (int c = 0; c < 8; ++c) v += s.weights[c] * vals[s.level][s.nodes[c]], wsum += s.weights[c];
    EXPECT_NEAR(wsum, 1.0, 1e-12);
    EXPECT_NEAR(v, f(x), 1e-12);
    ++levels_seen[s.level];
  }
  EXPECT_GT(levels_seen[0], 0);
  EXPECT_GT(levels_seen[1], 0);
  EXPECT_GT(levels_seen[2], 0);
}

TEST(Srg, AbsentFineNodesFallBackToTheCoarseLevel) {
  Srg g(unit_box(), 1.0 / 32);
  std::vector<std::uint8_t> level(g.cell_count(), 0);
  level[g.cell_index({2, 2, 2})] = 2;
  g.refine(level);
  EXPECT_EQ(g.node_count(2), 5 * 5 * 5);
  EXPECT_EQ(g.node_count(1), 3 * 3 * 3);
  EXPECT_EQ(g.find_node(2, {0, 0, 0}), -1);
  EXPECT_GE(g.find_node(2, {8, 8, 8}), 0);
  // A point far from the refined cell is sampled at level 0; one inside it at level 2.
  EXPECT_EQ(g.locate(Vec3(0.05, 0.9, 0.5)).level, 0);
  EXPECT_EQ(g.locate(Vec3(2.5 / 8, 2.5 / 8, 2.5 / 8)).level, 2);
  // Twins: the refined cell's corner exists at every level.
  const int fine = g.find_node(2, {8, 8, 8});
  EXPECT_EQ(g.coarser_twin(2, fine, 0), g.find_node(0, {2, 2, 2}));
  EXPECT_EQ(g.coarser_twin(2, g.find_node(2, {9, 8, 8}), 1), -1);
  // Node numbering: the cell's block of 4^3 at its lower corner in (z, y, x) order, then the
  // rim (its upper faces) in (z, y, x) order; every index is found back from its coordinates.
  for (int i = 0; i < g.node_count(2); ++i) {
    const Ijk c = g.node_coord(2, i);
    EXPECT_EQ(g.find_node(2, c), i);
    if (i < 64) {
      EXPECT_EQ(c, (Ijk{8 + i % 4, 8 + i / 4 % 4, 8 + i / 16}));
    } else {
      EXPECT_TRUE(c[0] == 12 || c[1] == 12 || c[2] == 12);
    }
    if (i > 64) {
      const Ijk a = g.node_coord(2, i - 1);
      EXPECT_LT(std::tie(a[2], a[1], a[0]), std::tie(c[2], c[1], c[0]));
    }
  }
}

// Two refined cells side by side share the face between them: the upper cell's block holds
// it, and only the nodes of the pair's upper faces are rim nodes.
TEST(Srg, NeighbouringBlocksShareTheirFace) {
  Srg g(unit_box(), 1.0 / 32);
  std::vector<std::uint8_t> level(g.cell_count(), 0);
  level[g.cell_index({2, 2, 2})] = 2;
  level[g.cell_index({3, 2, 2})] = 2;
  g.refine(level);
  EXPECT_EQ(g.node_count(2), 9 * 5 * 5);
  EXPECT_EQ(g.find_node(2, {12, 9, 9}), 64 + (1 * 16 + 1 * 4 + 0)) << "on the second cell's lower face";
  for (int i = 0; i < g.node_count(2); ++i) EXPECT_EQ(g.find_node(2, g.node_coord(2, i)), i);
  EXPECT_EQ(g.find_node(2, {17, 8, 8}), -1);
  EXPECT_EQ(g.find_node(2, {7, 8, 8}), -1);
}

TEST(Srg, UsesFarLessMemoryThanADenseGrid) {
  // The band's share of the domain shrinks as 1/N, so the saving grows with resolution.
  double previous = 0;
  for (int n : {64, 128, 256}) {
    RegionalLevelSet rls(unit_box(), 1.0 / n);
    rls.initialize({{rls.add_region(kFirstLiquid), sphere_sdf}});
    const double dense = std::pow(n + 1.0, 3) * sizeof(RlsValue);
    const double ratio = dense / rls.memory_bytes();
    EXPECT_GT(ratio, 1.5 * previous) << n;
    previous = ratio;
    std::printf("resolution %d: dense / SRG = %.2f\n", n, ratio);
    if (n == 256) {
      EXPECT_GT(ratio, 3.5);
    }
  }
}

}  // namespace
}  // namespace meniscus::tracker
