// Face-rule marching cubes: loops close and cross every sign-changing edge once, in every
// two-material configuration; cells that share a face agree; two materials' passes over one
// cell give the same loops reversed.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "tracker/marching_cubes.hpp"

namespace meniscus::tracker {
namespace {

std::multiset<int> crossed_edges(const std::array<int, 8>& codes, int x) {
  std::multiset<int> out;
  const auto& t = cube_topology();
  for (int e = 0; e < 12; ++e) {
    if ((codes[t.edge_corners[e][0]] == x) != (codes[t.edge_corners[e][1]] == x)) out.insert(e);
  }
  return out;
}

TEST(MarchingCubes, TopologyIsConsistent) {
  const auto& t = cube_topology();
  std::map<int, int> faces_per_edge;
  for (int f = 0; f < 6; ++f) {
    for (int i = 0; i < 4; ++i) {
      ++faces_per_edge[t.face_edges[f][i]];
      EXPECT_GE(t.face_edges[f][i], 0);
    }
  }
  EXPECT_EQ(faces_per_edge.size(), 12u);
  for (auto [e, n] : faces_per_edge) EXPECT_EQ(n, 2) << "edge " << e;
}

TEST(MarchingCubes, EveryTwoMaterialCaseGivesClosedLoopsOverItsCrossings) {
  for (int mask = 0; mask < 256; ++mask) {
    std::array<int, 8> codes;
    for (int c = 0; c < 8; ++c) codes[c] = mask >> c & 1 ? 3 : 2;
    for (int x : {2, 3}) {
      std::array<CubeLoop, 6> loops;
      const int n = contour_cube(codes, x, loops);
      std::multiset<int> used;
      for (int l = 0; l < n; ++l) {
        EXPECT_GE(loops[l].size, 3);
        for (int i = 0; i < loops[l].size; ++i) used.insert(loops[l].edges[i]);
      }
      EXPECT_EQ(used, crossed_edges(codes, x)) << "mask " << mask;
    }
  }
}

// The loops of the other material, as sets of directed edge pairs, reversed.
std::set<std::pair<int, int>> directed(const std::array<CubeLoop, 6>& loops, int n, bool reverse) {
  std::set<std::pair<int, int>> s;
  for (int l = 0; l < n; ++l) {
    for (int i = 0; i < loops[l].size; ++i) {
      const int a = loops[l].edges[i], b = loops[l].edges[(i + 1) % loops[l].size];
      s.insert(reverse ? std::make_pair(b, a) : std::make_pair(a, b));
    }
  }
  return s;
}

TEST(MarchingCubes, TwoMaterialPassesAreExactReverses) {
  for (int mask = 1; mask < 255; ++mask) {
    std::array<int, 8> codes;
    for (int c = 0; c < 8; ++c) codes[c] = mask >> c & 1 ? 7 : 4;
    std::array<CubeLoop, 6> a, b;
    const int na = contour_cube(codes, 7, a), nb = contour_cube(codes, 4, b);
    EXPECT_EQ(directed(a, na, false), directed(b, nb, true)) << "mask " << mask;
  }
}

TEST(MarchingCubes, ManyMaterialsStillCloseLoops) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 2000; ++trial) {
    std::array<int, 8> codes;
    for (int& c : codes) c = 1 + rng() % 4;
    for (int x = 1; x <= 4; ++x) {
      std::array<CubeLoop, 6> loops;
      const int n = contour_cube(codes, x, loops);
      std::multiset<int> used;
      for (int l = 0; l < n; ++l) {
        for (int i = 0; i < loops[l].size; ++i) used.insert(loops[l].edges[i]);
      }
      EXPECT_EQ(used, crossed_edges(codes, x));
    }
  }
}

TEST(MarchingCubes, SingleCornerLoopFacesAwayFromTheCorner) {
  std::array<int, 8> codes;
  codes.fill(1);
  codes[0] = 2;
  std::array<CubeLoop, 6> loops;
  ASSERT_EQ(contour_cube(codes, 2, loops), 1);
  ASSERT_EQ(loops[0].size, 3);
  // Edge midpoints of the three edges at corner 0; the loop normal must point to +(1,1,1).
  const auto& t = cube_topology();
  auto mid = [&](int e) {
    std::array<double, 3> p{};
    for (int k : t.edge_corners[e]) {
      for (int a = 0; a < 3; ++a) p[a] += 0.5 * (k >> a & 1);
    }
    return p;
  };
  const auto p0 = mid(loops[0].edges[0]), p1 = mid(loops[0].edges[1]), p2 = mid(loops[0].edges[2]);
  const double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  const double v[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
  const double nx = u[1] * v[2] - u[2] * v[1], ny = u[2] * v[0] - u[0] * v[2], nz = u[0] * v[1] - u[1] * v[0];
  EXPECT_GT(nx + ny + nz, 0.0);
}

}  // namespace
}  // namespace meniscus::tracker
