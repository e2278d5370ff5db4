// The velocity the tracker samples (tracker/fluid/surface_velocity): air sliding over a liquid
// at rest does not shear the liquid's free surface, and air far from it keeps its velocity.
#include <gtest/gtest.h>

#include "tracker/fluid/surface_velocity.hpp"

namespace meniscus::fluid {
namespace {

TEST(SurfaceVelocity, AirNextToTheLiquidMovesWithTheLiquid) {
  const CellGrid grid = CellGrid::covering(Aabb{Vec3::Zero(), Vec3::Ones()}, 1.0 / 32);
  MacVelocity vel;
  vel.layout = BlockLayout(grid);
  vel.layout.assign(std::vector<std::uint8_t>(vel.layout.block_count(), 1));
  for (auto& c : vel.u) c.assign(vel.layout.value_count(), 0.0);
  // Liquid at rest in the cells below j = 16; air above streaming along x at 5 m/s.
  tracker::CellMaterials m;
  m.grid = grid;
  m.material.assign(grid.count(), tracker::kAir);
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i <= 32; ++i) {
        if (i < 32 && j < 16) m.material[grid.index(i, j, k)] = tracker::kFirstLiquid;
        if (j >= 16) vel.u[0][vel.layout.offset(i, j, k)] = 5.0;
      }
  const SolidFractions walls(grid, {}, false);
  const MacVelocity s = surface_velocity(vel, m, walls, 3);
  const double surface_y = 0.5 + 0.25 / 32;  // a vertex a quarter cell above the free surface
  EXPECT_NEAR(vel.sample({0.5, surface_y, 0.5})[0], 5.0 * 0.75, 1e-9) << "the solver's field blends the air in";
  EXPECT_NEAR(s.sample({0.5, surface_y, 0.5})[0], 0.0, 1e-12) << "the tracker's moves with the liquid";
  EXPECT_NEAR(s.sample({0.5, 0.9, 0.5})[0], 5.0, 1e-12) << "air far from the liquid keeps its velocity";
  EXPECT_NEAR(s.sample({0.5, 0.25, 0.5})[0], 0.0, 1e-12);
}

}  // namespace
}  // namespace meniscus::fluid
