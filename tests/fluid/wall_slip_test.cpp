// The slip walls of the velocity the tracker samples (tracker/fluid/wall_slip): a liquid resting
// on a container's floor that lies on a face plane of the lattice (a glass whose base is a whole
// number of cells thick) must not be lifted off it, or pushed into it, by the flow one cell above.
#include <gtest/gtest.h>

#include "tracker/fluid/wall_slip.hpp"

#include <cmath>

namespace meniscus::fluid {
namespace {

// Upwelling liquid sliding along x over a floor at height `floor`; what the projection did not
// set (the faces below `first_projected` of y, and the x-faces of cells below it) holds the
// extrapolation from above, as FluidSolver::extrapolate leaves it.
MacVelocity upwelling(const CellGrid& grid, int first_projected, std::array<std::vector<std::uint8_t>, 3>& projected) {
  MacVelocity vel;
  vel.layout = BlockLayout(grid);
  vel.layout.assign(std::vector<std::uint8_t>(vel.layout.block_count(), 1));
  for (int a = 0; a < 3; ++a) {
    vel.u[a].assign(vel.layout.value_count(), 0.0);
    projected[a].assign(vel.layout.value_count(), 0);
    for (long o = 0; o < long(vel.layout.value_count()); ++o) {
      const Ijk p = vel.layout.point(o);
      vel.u[a][o] = a == 0 ? 0.3 : a == 1 ? 1.0 : 0.0;
      projected[a][o] = p[1] >= (a == 1 ? first_projected : first_projected - 1);
    }
  }
  return vel;
}

TEST(WallSlip, AFloorOnAFacePlaneHoldsNoNormalVelocity) {
  const double dx = 1.0 / 16;
  const CellGrid grid = CellGrid::covering(Aabb{Vec3::Zero(), Vec3::Ones()}, dx);
  const double floor = 3 * dx;  // the faces j = 3 lie on it
  const SolidFractions walls(grid, [&](const Vec3& x) { return x[1] - floor; }, true);
  std::array<std::vector<std::uint8_t>, 3> projected;
  MacVelocity vel = upwelling(grid, 4, projected);
  EXPECT_GT(constrain_to_walls(vel, walls, projected), 0);
  const Vec3 on_floor(0.5, floor, 0.5), half_up(0.5, floor + 0.5 * dx, 0.5);
  EXPECT_NEAR(vel.sample(on_floor)[1], 0.0, 1e-9) << "a vertex on the floor leaves it";
  EXPECT_NEAR(vel.sample(on_floor)[0], 0.3, 1e-9) << "and slides along it";
  EXPECT_NEAR(vel.sample(half_up)[1], 0.5, 1e-9) << "the normal part grows linearly off the wall";
}

// A floor tilted along x, a quarter cell below a face plane under the sample line: that face,
// outside the wall but within a cell of it, keeps a quarter of its velocity's normal part; the
// faces on the domain's own floor stay closed, though the tilted normal has a part along y.
TEST(WallSlip, NormalVelocityFallsLinearlyToTheWall) {
  const double dx = 1.0 / 16, tilt = 0.3;
  const CellGrid grid = CellGrid::covering(Aabb{Vec3::Zero(), Vec3::Ones()}, dx);
  const Vec3 n = Vec3(-tilt, 1, 0).normalized();
  const Vec3 x3 = grid.center(8, 3, 8) - Vec3(0, 0.5 * dx, 0);  // the y-face (8, 3, 8)
  const SolidFractions walls(grid, [&](const Vec3& x) { return n.dot(x - x3) + 0.25 * dx; }, true);
  std::array<std::vector<std::uint8_t>, 3> projected;
  MacVelocity vel = upwelling(grid, 4, projected);
  for (long o = 0; o < long(vel.layout.value_count()); ++o) {
    if (vel.layout.point(o)[1] == 0) vel.u[1][o] = 0.0;  // the domain's floor, as extrapolate leaves it
  }
  const Vec3 v = vel.sample(x3);
  constrain_to_walls(vel, walls, projected);
  const double expected = v[1] - 0.75 * v.dot(n) * n[1];
  EXPECT_NEAR(vel.u[1][vel.layout.offset(8, 3, 8)], expected, 1e-9) << "d = dx / 4 keeps a quarter";
  EXPECT_GT(std::abs(expected - v[1]), 0.1);
  EXPECT_EQ(vel.u[1][vel.layout.offset(8, 0, 8)], 0.0) << "the domain's floor opened";
}

}  // namespace
}  // namespace meniscus::fluid
