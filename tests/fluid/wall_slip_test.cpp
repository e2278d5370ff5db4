// The slip walls of the velocity the tracker samples (tracker/fluid/wall_slip): a liquid resting
// on a container's floor that lies on a face plane of the lattice (a glass whose base is a whole
// number of cells thick) must not be lifted off it, or pushed into it, by the flow one cell above.
#include <gtest/gtest.h>

#include "tracker/fluid/wall_slip.hpp"

namespace meniscus::fluid {
namespace {

TEST(WallSlip, AFloorOnAFacePlaneHoldsNoNormalVelocity) {
  const double dx = 1.0 / 16;
  const CellGrid grid = CellGrid::covering(Aabb{Vec3::Zero(), Vec3::Ones()}, dx);
  const double floor = 3 * dx;  // the faces j = 3 lie on it
  const SolidFractions walls(grid, [&](const Vec3& x) { return x[1] - floor; }, true);
  MacVelocity vel;
  vel.layout = BlockLayout(grid);
  vel.layout.assign(std::vector<std::uint8_t>(vel.layout.block_count(), 1));
  for (auto& c : vel.u) c.assign(vel.layout.value_count(), 0.0);
  // Upwelling liquid sliding along x; what the projection did not set (the faces on and under
  // the floor) holds the extrapolation from above, as FluidSolver::extrapolate leaves it.
  std::array<std::vector<std::uint8_t>, 3> projected;
  for (int a = 0; a < 3; ++a) {
    projected[a].assign(vel.layout.value_count(), 0);
    for (long o = 0; o < long(vel.layout.value_count()); ++o) {
      const Ijk p = vel.layout.point(o);
      vel.u[a][o] = a == 0 ? 0.3 : a == 1 ? 1.0 : 0.0;
      projected[a][o] = p[1] > (a == 1 ? 3 : 2);
    }
  }
  EXPECT_GT(constrain_to_walls(vel, walls, projected), 0);
  const Vec3 on_floor(0.5, floor, 0.5), half_up(0.5, floor + 0.5 * dx, 0.5);
  EXPECT_NEAR(vel.sample(on_floor)[1], 0.0, 1e-9) << "a vertex on the floor leaves it";
  EXPECT_NEAR(vel.sample(on_floor)[0], 0.3, 1e-9) << "and slides along it";
  EXPECT_NEAR(vel.sample(half_up)[1], 0.5, 1e-9) << "the normal part grows linearly off the wall";
}

}  // namespace
}  // namespace meniscus::fluid
