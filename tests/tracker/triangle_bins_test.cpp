// Splicing patches into S (SurfaceMesh::replace_triangles) and the centroid bins that follow it:
// after any sequence of splices, the bins find exactly the triangles a full scan finds.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "tracker/primitive_meshes.hpp"
#include "tracker/triangle_bins.hpp"

namespace meniscus::tracker {
namespace {

// Triangles of S whose centroid lies within `reach` cells of a cell of `cells`, by a full scan.
std::vector<int> near_by_scan(const SurfaceMesh& s, const MarkedCells& cells, int reach) {
  std::vector<int> out;
  const std::vector<Ijk> marked = cells.sorted();
  for (int t = 0; t < s.triangle_count(); ++t) {
    const auto& v = s.triangles()[t].v;
    const Ijk c = cells.cell_of((s.positions()[v[0]] + s.positions()[v[1]] + s.positions()[v[2]]) / 3.0);
    const bool hit = std::any_of(marked.begin(), marked.end(), [&](const Ijk& m) {
      return std::abs(c[0] - m[0]) <= reach && std::abs(c[1] - m[1]) <= reach && std::abs(c[2] - m[2]) <= reach;
    });
    if (hit) out.push_back(t);
  }
  return out;
}

TEST(ReplaceTriangles, FewerAddedMoveTheLastTrianglesIntoTheGaps) {
  SurfaceMesh s = make_icosphere(Vec3::Zero(), 1.0, 0.5, kFirstLiquid);
  const std::vector<Triangle> before = s.triangles();
  const int n = s.triangle_count();
  const std::vector<int> removed = {1, 3, n - 2};
  const std::vector<Triangle> added = {before[0]};
  const auto moves = s.replace_triangles(removed, added);
  ASSERT_EQ(s.triangle_count(), n - 2);
  EXPECT_EQ(s.triangles()[1].v, before[0].v);  // the first added takes the first slot
  // The slots left over are filled from the highest: the last triangle goes into slot n - 2,
  // then from there into slot 3 (moves apply in order; a triangle may move twice).
  ASSERT_EQ(moves.size(), 2u);
  EXPECT_EQ(moves[0], std::make_pair(n - 1, n - 2));
  EXPECT_EQ(moves[1], std::make_pair(n - 2, 3));
  EXPECT_EQ(s.triangles()[3].v, before[n - 1].v);
  EXPECT_EQ(s.triangles()[2].v, before[2].v);  // kept slots below the gaps stay
}

TEST(TriangleBins, FollowRandomSplicesExactly) {
  SurfaceMesh s = make_icosphere(Vec3::Constant(0.5), 0.3, 0.05, kFirstLiquid);
  const MarkedCells lattice(Vec3::Zero(), 0.1);
  TriangleBins bins(s, lattice);
  std::mt19937 rng(7);
  for (int round = 0; round < 40; ++round) {
    // Remove a random set of triangles and add a random number of copies of others (positions
    // do not matter to the bins, only centroids).
    std::vector<int> removed;
    for (int t = 0; t < s.triangle_count(); ++t) {
      if (rng() % 20 == 0) removed.push_back(t);
    }
    std::vector<Triangle> added;
    const int count = static_cast<int>(rng() % (2 * removed.size() + 2));
    for (int k = 0; k < count; ++k) added.push_back(s.triangles()[rng() % s.triangle_count()]);
    const auto moves = s.replace_triangles(removed, added);
    bins.replaced(s, removed, static_cast<int>(added.size()), moves);
    MarkedCells cells(lattice.origin(), lattice.spacing());
    cells.insert({static_cast<int>(rng() % 10), static_cast<int>(rng() % 10), static_cast<int>(rng() % 10)});
    cells.insert({5, 5, 5});
    for (int reach : {0, 1, 3}) ASSERT_EQ(bins.near(cells, reach), near_by_scan(s, cells, reach)) << round;
  }
}

}  // namespace
}  // namespace meniscus::tracker
