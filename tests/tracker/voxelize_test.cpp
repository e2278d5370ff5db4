// Grid-scanning voxelization (§5.1): node states, exact crossing counts on degenerate lines,
// and agreement of the three axes' scans.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "tracker/primitive_meshes.hpp"
#include "tracker/voxelize.hpp"

namespace meniscus::tracker {
namespace {

Srg grid_at(double h, int level) {
  Aabb b;
  b.extend(Vec3::Zero());
  b.extend(Vec3::Ones());
  Srg g(b, h);
  g.refine(std::vector<std::uint8_t>(g.cell_count(), static_cast<std::uint8_t>(level)));
  return g;
}

TEST(Voxelize, SphereStatesAndAxisAgreement) {
  const Srg g = grid_at(1.0 / 32, 2);
  const Vec3 c(0.52, 0.47, 0.51);
  const SurfaceMesh s = make_icosphere(c, 0.3, 0.02, kFirstLiquid);
  const Voxelization v = voxelize(s, g);
  EXPECT_EQ(v.axis_disagreements, 0);
  int inside = 0;
  for (int l = 0; l < Srg::kLevels; ++l) {
    for (int i = 0; i < g.node_count(l); ++i) {
      const double r = (g.node_position(l, i) - c).norm();
      const NodeState& st = v.states[l][i];
      if (r < 0.29) {
        EXPECT_EQ(st.kind, NodeState::Kind::inside);
        EXPECT_EQ(st.material, kFirstLiquid);
        ++inside;
      }
      if (r > 0.301) {
        EXPECT_EQ(st.kind, NodeState::Kind::empty);
      }
    }
  }
  EXPECT_GT(inside, 1000);
  // Every crossing lies on its edge, and along each axis the crossings balance per line.
  for (int a = 0; a < 3; ++a) {
    int net = 0;
    for (const auto& e : v.crossings[Srg::kFinest][a]) {
      EXPECT_GE(e.t, 0.0f);
      EXPECT_LT(e.t, 1.0f);
      net += e.sign;
    }
    EXPECT_EQ(net, 0) << "axis " << a;
  }
}

// A box and an octahedron whose vertices sit on grid nodes and whose edges run along grid
// lines: every line through a vertex or along an edge must still count its crossings exactly.
void expect_exact(const SurfaceMesh& s, const Srg& g, const std::function<int(const Vec3&)>& truth) {
  const Voxelization v = voxelize(s, g);
  for (int l = 0; l < Srg::kLevels; ++l) {
    for (int i = 0; i < g.node_count(l); ++i) {
      const int t = truth(g.node_position(l, i));
      if (t < 0) continue;  // on the surface: either answer is consistent
      const NodeState& st = v.states[l][i];
      EXPECT_EQ(st.kind, t ? NodeState::Kind::inside : NodeState::Kind::empty)
          << "level " << l << " node " << g.node_position(l, i).transpose();
    }
  }
}

TEST(Voxelize, GridLinesThroughVerticesAndAlongEdgesCountExactly) {
  const Srg g = grid_at(1.0 / 32, 2);
  const Vec3 lo(0.25, 0.375, 0.25), hi(0.75, 0.625, 0.5);  // on coarse nodes
  const SurfaceMesh box = make_box(lo, hi, 1.0 / 16, kFirstLiquid);
  expect_exact(box, g, [&](const Vec3& p) {
    const double e = 1e-9;
    if ((p.array() > lo.array() + e).all() && (p.array() < hi.array() - e).all()) return 1;
    if ((p.array() < lo.array() - e).any() || (p.array() > hi.array() + e).any()) return 0;
    return -1;
  });
  // Octahedron |x - c|_1 < r with its six vertices on grid lines through the centre.
  const Vec3 c(0.5, 0.5, 0.5);
  const double r = 0.25;
  SurfaceMesh oct;
  const int m = kFirstLiquid + 1;
  std::array<int, 6> v;
  for (int a = 0; a < 3; ++a) {
    v[2 * a] = oct.add_vertex(c + r * Vec3::Unit(a), m);
    v[2 * a + 1] = oct.add_vertex(c - r * Vec3::Unit(a), m);
  }
  // Faces: one per octant, wound outward.
  for (int sx : {0, 1}) {
    for (int sy : {0, 1}) {
      for (int sz : {0, 1}) {
        int a = v[sx], b = v[2 + sy], d = v[4 + sz];
        if ((sx + sy + sz) % 2 == 1) std::swap(b, d);
        oct.add_triangle(a, b, d, m);
      }
    }
  }
  expect_exact(oct, g, [&](const Vec3& p) {
    const double l1 = (p - c).cwiseAbs().sum();
    return l1 < r - 1e-9 ? 1 : l1 > r + 1e-9 ? 0 : -1;
  });
}

TEST(Voxelize, OverlapsAndInsideOutSurfacesAreFound) {
  const Srg g = grid_at(1.0 / 32, 1);
  SurfaceMesh s = make_icosphere({0.4, 0.5, 0.5}, 0.2, 0.03, kFirstLiquid);
  s.append(make_icosphere({0.6, 0.5, 0.5}, 0.2, 0.03, kFirstLiquid + 1));
  s.append(make_icosphere({0.5, 0.5, 0.5}, 0.05, 0.03, kFirstLiquid + 1), true);  // an inside-out shell
  const Voxelization v = voxelize(s, g);
  auto state_at = [&](const Vec3& p) {
    const int i = g.find_node(1, {int(std::lround(p.x() * 16)), int(std::lround(p.y() * 16)), int(std::lround(p.z() * 16))});
    return v.states[1].at(i);
  };
  EXPECT_EQ(state_at({0.25, 0.5, 0.5}).kind, NodeState::Kind::inside);
  EXPECT_EQ(state_at({0.25, 0.5, 0.5}).material, kFirstLiquid);
  EXPECT_EQ(state_at({0.75, 0.5, 0.5}).material, kFirstLiquid + 1);
  EXPECT_EQ(state_at({0.4375, 0.5, 0.5}).kind, NodeState::Kind::intra_intersecting);  // in both spheres
  // Both spheres and the reversed shell of the second material: its counter cancels to zero,
  // leaving only the first material.
  const NodeState centre = state_at({0.5, 0.5, 0.5});
  EXPECT_EQ(centre.kind, NodeState::Kind::inside);
  EXPECT_EQ(centre.material, kFirstLiquid);
  EXPECT_EQ(v.axis_disagreements, 0);
  // The reversed shell alone: its inside has counter -1 (self-intersecting).
  SurfaceMesh inv;
  inv.append(make_icosphere({0.5, 0.5, 0.5}, 0.2, 0.03, kFirstLiquid), true);
  const Voxelization vi = voxelize(inv, g);
  const int i = g.find_node(1, {8, 8, 8});
  EXPECT_EQ(vi.states[1][i].kind, NodeState::Kind::self_intersecting);
  EXPECT_EQ(vi.states[1][i].counter, -1);
}

TEST(Voxelize, CostGrowsWithTrianglesNotMaterials) {
  const Srg g = grid_at(1.0 / 32, 1);
  SurfaceMesh one = make_icosphere({0.5, 0.5, 0.5}, 0.3, 0.02, kFirstLiquid);
  SurfaceMesh many;
  for (int k = 0; k < 4; ++k) {
    const Vec3 c(0.3 + 0.4 * (k & 1), 0.3 + 0.4 * (k >> 1), 0.5);
    many.append(make_icosphere(c, 0.15, 0.01, kFirstLiquid + k));
  }
  const auto a = voxelize(one, g), b = voxelize(many, g);
  EXPECT_EQ(b.axis_disagreements, 0);
  // Candidate tests scale with the triangles in the lines' bins, whatever the material count.
  const double per_tri_one = double(a.triangles_tested) / one.triangle_count();
  const double per_tri_many = double(b.triangles_tested) / many.triangle_count();
  EXPECT_LT(per_tri_many, 2.0 * per_tri_one);
}

// Lines are scanned in parallel: the states, crossings and counts are those of one thread.
TEST(Voxelize, DoesNotDependOnTheThreadCount) {
  const Srg g = grid_at(1.0 / 40, 2);
  SurfaceMesh s = make_icosphere(Vec3(0.45, 0.5, 0.52), 0.3, 0.02, kFirstLiquid);
  s.append(make_icosphere(Vec3(0.6, 0.55, 0.5), 0.2, 0.015, kFirstLiquid + 1));  // overlapping
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return voxelize(s, g);
  };
  const Voxelization one = run(1), two = run(2);
  EXPECT_EQ(one.triangles_tested, two.triangles_tested);
  EXPECT_EQ(one.axis_disagreements, two.axis_disagreements);
  for (int l = 0; l < Srg::kLevels; ++l) {
    ASSERT_TRUE(one.states[l] == two.states[l]) << "level " << l;
    for (int a = 0; a < 3; ++a) {
      ASSERT_EQ(one.start[l][a], two.start[l][a]);
      ASSERT_EQ(one.crossings[l][a].size(), two.crossings[l][a].size());
      for (size_t k = 0; k < one.crossings[l][a].size(); ++k) {
        const EdgeCrossing &x = one.crossings[l][a][k], &y = two.crossings[l][a][k];
        ASSERT_TRUE(x.t == y.t && x.material == y.material && x.sign == y.sign && x.triangle == y.triangle);
      }
    }
  }
  const Voxelization fine = voxelize(s, g, Srg::kFinest);  // the coarser levels left out
  EXPECT_TRUE(fine.states[0].empty());
  EXPECT_TRUE(fine.states[Srg::kFinest] == one.states[Srg::kFinest]);
}

}  // namespace
}  // namespace meniscus::tracker
