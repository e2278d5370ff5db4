// Topology detection (§5.2-5.3): which configurations make complex cells, the flood fill's
// simple boundaries, and material estimation of ambiguous nodes (Eq. 11).
#include <gtest/gtest.h>

#include <set>

#include "tracker/cell_test.hpp"
#include "tracker/material_estimate.hpp"
#include "tracker/mesh_distance.hpp"
#include "tracker/primitive_meshes.hpp"

namespace meniscus::tracker {
namespace {

Srg band_grid(const SurfaceMesh& mesh, double h = 1.0 / 32) {
  Aabb b;
  b.extend(Vec3::Zero());
  b.extend(Vec3::Ones());
  Srg g(b, h);
  g.refine(mesh_band_levels(mesh, g, 3.0, {}));
  return g;
}

SurfaceMesh two_spheres(double gap, MaterialId a, MaterialId b) {
  const double r = 0.2;
  SurfaceMesh s = make_icosphere({0.5 - r - 0.5 * gap, 0.5, 0.5}, r, 0.02, a);
  s.append(make_icosphere({0.5 + r + 0.5 * gap, 0.5, 0.5}, r, 0.02, b));
  return s;
}

TEST(CellTest, SeparateSurfacesMakeNoComplexCells) {
  const SurfaceMesh s = two_spheres(0.1, kFirstLiquid, kFirstLiquid);
  const Srg g = band_grid(s);
  const CellTestResult r = cell_test(g, voxelize(s, g));
  EXPECT_GT(r.cells_tested, 100);
  EXPECT_TRUE(r.complex_cells.empty());
  EXPECT_TRUE(r.regions.empty());
}

TEST(CellTest, OverlappingSameMaterialIsComplexOnlyNearTheOverlap) {
  const SurfaceMesh s = two_spheres(-0.06, kFirstLiquid, kFirstLiquid);
  const Srg g = band_grid(s);
  const CellTestResult r = cell_test(g, voxelize(s, g));
  ASSERT_FALSE(r.complex_cells.empty());
  ASSERT_EQ(r.regions.size(), 1u);  // one merge, one region
  for (const Ijk& c : r.regions[0]) {
    const double x = (c[0] + 0.5) / 16.0;
    EXPECT_LT(std::abs(x - 0.5), 0.25) << "marked far from the merge";
  }
}

TEST(CellTest, ContactOfTwoLiquidsIsDitchingNotComplex) {
  // Different materials a sliver apart (less than 2h) along a wide face: ditching edges, no
  // complex cell (a contact interface is not a topology event).
  SurfaceMesh s = make_box({0.2, 0.31, 0.31}, {0.49, 0.69, 0.69}, 0.03, kFirstLiquid);
  s.append(make_box({0.495, 0.31, 0.31}, {0.8, 0.69, 0.69}, 0.03, kFirstLiquid + 1));
  const Srg g = band_grid(s);
  const CellTestResult r = cell_test(g, voxelize(s, g));
  EXPECT_GT(r.ditching_edges, 0);
  EXPECT_TRUE(r.complex_cells.empty());
}

TEST(CellTest, OverlapOfTwoLiquidsIsComplex) {
  const SurfaceMesh s = two_spheres(-0.03, kFirstLiquid, kFirstLiquid + 1);
  const Srg g = band_grid(s);
  const CellTestResult r = cell_test(g, voxelize(s, g));
  EXPECT_GT(r.ridging_edges, 0);
  EXPECT_FALSE(r.complex_cells.empty());
}

TEST(CellTest, InsideOutSurfacesAreComplex) {
  // A sphere turned inside out (counter -1 inside).
  SurfaceMesh inverted;
  inverted.append(make_icosphere({0.5, 0.5, 0.5}, 0.2, 0.02, kFirstLiquid), true);
  const Srg g1 = band_grid(inverted);
  EXPECT_FALSE(cell_test(g1, voxelize(inverted, g1)).complex_cells.empty());
  // A cap pushed through the opposite wall: the surface folds over itself.
  SurfaceMesh folded = make_icosphere({0.5, 0.5, 0.5}, 0.3, 0.02, kFirstLiquid);
  for (Vec3& p : folded.mutable_positions()) {
    if (p.x() > 0.72) p.x() -= 0.6;
  }
  const Srg g2 = band_grid(folded);
  const CellTestResult r = cell_test(g2, voxelize(folded, g2));
  EXPECT_FALSE(r.complex_cells.empty());
}

TEST(CellTest, DefectsBetweenTwoNodesAreComplex) {
  // Slabs thinner than the 2h spacing (nodes at multiples of 1/16), so no node is inside them
  // and only the order of the crossings along an edge can show what is wrong.
  auto complex = [](const SurfaceMesh& s) {
    const Srg g = band_grid(s);
    return cell_test(g, voxelize(s, g)).complex_cells.size();
  };
  SurfaceMesh inside_out;  // crushed until its faces passed each other (bench/stress seed 1000009)
  inside_out.append(make_box({0.51, 0.3, 0.3}, {0.55, 0.7, 0.7}, 0.02, kFirstLiquid), true);
  EXPECT_GT(complex(inside_out), 0u);
  SurfaceMesh overlap = make_box({0.505, 0.3, 0.3}, {0.545, 0.7, 0.7}, 0.02, kFirstLiquid);
  overlap.append(make_box({0.515, 0.3, 0.3}, {0.555, 0.7, 0.7}, 0.02, kFirstLiquid + 1));
  EXPECT_GT(complex(overlap), 0u);  // two liquids pressed into each other (seeds 1000086, 1000088)
  SurfaceMesh contact = make_box({0.505, 0.3, 0.3}, {0.53, 0.7, 0.7}, 0.02, kFirstLiquid);
  contact.append(make_box({0.5295, 0.3, 0.3}, {0.555, 0.7, 0.7}, 0.02, kFirstLiquid + 1));
  EXPECT_EQ(complex(contact), 0u);  // a contact within the tolerance is not an event
}

TEST(CellTest, FacesOnLatticePlanesAreNotComplex) {
  // Every face of the box on a plane of 2h nodes: the scans put the nodes on either side, and
  // an edge from such a node meets its crossing at t = 0.
  const SurfaceMesh s = make_box({0.25, 0.25, 0.25}, {0.75, 0.5, 0.75}, 1.0 / 48, kFirstLiquid);
  const Srg g = band_grid(s);
  EXPECT_TRUE(cell_test(g, voxelize(s, g)).complex_cells.empty());
}

TEST(CellTest, FloodFillEndsOnSimpleFaces) {
  const SurfaceMesh s = two_spheres(-0.08, kFirstLiquid, kFirstLiquid + 1);
  const Srg g = band_grid(s);
  const Voxelization v = voxelize(s, g);
  const CellTestResult r = cell_test(g, v);
  ASSERT_FALSE(r.regions.empty());
  EXPECT_EQ(r.blocked_by_band, 0);
  std::set<Ijk> marked;
  for (const auto& region : r.regions) marked.insert(region.begin(), region.end());
  for (const Ijk& c : marked) {
    for (int a = 0; a < 3; ++a) {
      for (int side = 0; side < 2; ++side) {
        Ijk nb = c;
        nb[a] += side ? 1 : -1;
        if (marked.count(nb)) continue;
        const int u = (a + 1) % 3, w = (a + 2) % 3;
        for (int k = 0; k < 2; ++k) {
          for (int dir : {u, w}) {
            Ijk p = c;
            p[a] += side;
            p[dir == u ? w : u] += k;
            Ijk q = p;
            ++q[dir];
            const int n0 = g.find_node(1, p), n1 = g.find_node(1, q);
            ASSERT_GE(n0, 0);
            ASSERT_GE(n1, 0);
            const EdgeClass e = classify_edge(v, n0, n1, dir);
            EXPECT_FALSE(e.ridging || e.multi_crossed);
          }
        }
      }
    }
  }
}

TEST(MaterialEstimate, AmbiguousNodesTakeThePreviousMaterial) {
  // Before: two boxes meeting at x = 0.5. Now: they overlap over [0.45, 0.55].
  SurfaceMesh before = make_box({0.2, 0.3, 0.3}, {0.5, 0.7, 0.7}, 0.05, kFirstLiquid);
  before.append(make_box({0.5, 0.3, 0.3}, {0.8, 0.7, 0.7}, 0.05, kFirstLiquid + 1));
  SurfaceMesh now = make_box({0.2, 0.3, 0.3}, {0.55, 0.7, 0.7}, 0.05, kFirstLiquid);
  now.append(make_box({0.45, 0.3, 0.3}, {0.8, 0.7, 0.7}, 0.05, kFirstLiquid + 1));
  const Srg g = band_grid(now, 1.0 / 40);
  const Voxelization vb = voxelize(before, g), vn = voxelize(now, g);
  const MaterialField old_field = material_field(before, g, vb, 0.1);
  MaterialField field = material_field(now, g, vn, 0.1);
  int ambiguous = 0;
  for (const auto& level : field) {
    for (const auto& v : level) ambiguous += v.code < 0;
  }
  ASSERT_GT(ambiguous, 0);
  const int decided = estimate_materials(field, g, vn, [](const Vec3& x) { return x; }, {&g, &old_field}, nullptr);
  EXPECT_EQ(decided, ambiguous);
  for (int l = 0; l < Srg::kLevels; ++l) {
    for (int i = 0; i < g.node_count(l); ++i) {
      if (vn.states[l][i].kind != NodeState::Kind::intra_intersecting) continue;
      const double x = g.node_position(l, i).x();
      if (x < 0.49) {
        EXPECT_EQ(field[l][i].code, kFirstLiquid) << x;
      }
      if (x > 0.51) {
        EXPECT_EQ(field[l][i].code, kFirstLiquid + 1) << x;
      }
    }
  }
}

}  // namespace
}  // namespace meniscus::tracker
