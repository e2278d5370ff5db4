// Volume control: the controller's targets push a liquid's volume back, and the projection
// leaves exactly the target divergence in that liquid's cells.
#include <gtest/gtest.h>

#include <cmath>

#include "tracker/fluid/fluid_solver.hpp"
#include "tracker/fluid/volume_control.hpp"

namespace meniscus::fluid {
namespace {

using tracker::kAir;
using tracker::kFirstLiquid;

TEST(VolumeControl, TargetsPushEachLiquidBackToItsFirstVolume) {
  VolumeControl vc(0.05);
  const double dt = 0.01;
  auto t = vc.targets({{kAir, 5.0}, {kFirstLiquid, 1.0}, {kFirstLiquid + 1, 2.0}}, kFirstLiquid + 2, dt);
  ASSERT_EQ(t.size(), size_t(kFirstLiquid + 2));
  EXPECT_EQ(t[kAir], 0.0);
  EXPECT_EQ(t[kFirstLiquid], 0.0) << "at its target";
  t = vc.targets({{kFirstLiquid, 1.01}, {kFirstLiquid + 1, 1.98}}, kFirstLiquid + 2, dt);
  EXPECT_LT(t[kFirstLiquid], 0.0) << "too much: shrink";
  EXPECT_GT(t[kFirstLiquid + 1], 0.0) << "too little: grow";
  // A kept error grows the integral term: the push gets stronger.
  const double first = t[kFirstLiquid];
  t = vc.targets({{kFirstLiquid, 1.01}}, kFirstLiquid + 2, dt);
  EXPECT_LT(t[kFirstLiquid], first);
  // The gain is limited to half a step's worth, whatever the time constant.
  VolumeControl fast(1e-6);
  fast.targets({{kFirstLiquid, 1.0}}, kFirstLiquid + 1, dt);
  EXPECT_NEAR(fast.targets({{kFirstLiquid, 1.01}}, kFirstLiquid + 1, dt)[kFirstLiquid], -(50 * 0.01 + 625 * 1e-4), 1e-9);
}

TEST(VolumeControl, ProjectionLeavesTheTargetDivergenceInTheLiquid) {
  const CellGrid g = CellGrid::covering(Aabb{Vec3::Zero(), Vec3::Ones()}, 1.0 / 16);
  tracker::CellMaterials cm;
  cm.grid = g;
  cm.material.assign(g.count(), kAir);
  for (auto& c : cm.crossing) c.assign(g.count(), -1.0f);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        if ((g.center(i, j, k) - Vec3(0.5, 0.4, 0.5)).norm() < 0.2) cm.material[g.index(i, j, k)] = kFirstLiquid;
      }
  FluidOptions opt;
  opt.gravity = Vec3::Zero();
  FluidSolver solver(g, {0, 1.2, 1000}, SolidFractions(g, nullptr, true), opt);
  const double d = 0.7;
  solver.step(cm, 0, 0.01, {0.0, 0.0, d});
  const MacVelocity& vel = solver.velocity();
  const auto u = [&](int a, int i, int j, int k) {
    const long o = vel.layout.offset(i, j, k);
    return o < 0 ? 0.0 : vel.u[a][o];
  };
  double worst = 0;
  int cells = 0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const double div = (u(0, i + 1, j, k) - u(0, i, j, k) + u(1, i, j + 1, k) - u(1, i, j, k) +
                            u(2, i, j, k + 1) - u(2, i, j, k)) / g.dx;
        const bool liquid = cm.material[g.index(i, j, k)] == kFirstLiquid;
        worst = std::max(worst, std::abs(div - (liquid ? d : 0.0)));
        cells += liquid;
      }
  EXPECT_GT(cells, 100);
  EXPECT_LT(worst, 1e-4 * d);
}

}  // namespace
}  // namespace meniscus::fluid
