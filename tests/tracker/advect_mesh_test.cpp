// RK3 vertex advection: exact return after a period of rotation, third-order convergence.
#include <gtest/gtest.h>

#include <cmath>

#include "tracker/advect_mesh.hpp"
#include "tracker/primitive_meshes.hpp"

namespace meniscus::tracker {
namespace {

// Rigid rotation about the z axis through (0.5, 0.5), one turn per unit time.
class Spin final : public VelocityField {
 public:
  Vec3 at(const Vec3& x, double) const override {
    const double w = 2 * M_PI;
    return {-w * (x.y() - 0.5), w * (x.x() - 0.5), 0.0};
  }
};

double period_error(int steps) {
  const Spin u;
  const Vec3 start(0.8, 0.5, 0.2);
  Vec3 x = start;
  const double dt = 1.0 / steps;
  for (int i = 0; i < steps; ++i) x = rk3_step(u, x, i * dt, dt);
  return (x - start).norm();
}

TEST(Rk3, ReturnsAfterOnePeriodOfRotation) { EXPECT_LT(period_error(1000), 1e-6); }

TEST(Rk3, ErrorShrinksAtThirdOrder) {
  const double e1 = period_error(100), e2 = period_error(200), e3 = period_error(400);
  const double order1 = std::log2(e1 / e2), order2 = std::log2(e2 / e3);
  EXPECT_NEAR(order1, 3.0, 0.15);
  EXPECT_NEAR(order2, 3.0, 0.15);
}

// dx/dt = t^2: RK3 integrates polynomials of degree 2 in t exactly.
class TimeQuadratic final : public VelocityField {
 public:
  Vec3 at(const Vec3&, double t) const override { return {t * t, 0, 0}; }
};

TEST(Rk3, UsesStageTimesCorrectly) {
  const TimeQuadratic u;
  const Vec3 x = rk3_step(u, Vec3::Zero(), 1.0, 0.5);
  EXPECT_NEAR(x.x(), (1.5 * 1.5 * 1.5 - 1.0) / 3.0, 1e-14);
}

TEST(AdvectMesh, MovesLiquidVerticesAndKeepsSolidOnes) {
  SurfaceMesh s = make_icosphere({0.7, 0.5, 0.5}, 0.1, 0.05, kFirstLiquid);
  s.append(make_box({0.1, 0.1, 0.1}, {0.2, 0.2, 0.2}, 0.1, kSolid));
  const SurfaceMesh before = s;
  const Spin u;
  const int steps = 400;
  for (int i = 0; i < steps / 4; ++i) advect_mesh(s, u, i * (1.0 / steps), 1.0 / steps);
  double moved = 0;
  for (int i = 0; i < s.vertex_count(); ++i) {
    const double d = (s.positions()[i] - before.positions()[i]).norm();
    if (s.vertex_materials()[i] == kSolid) {
      EXPECT_EQ(d, 0.0);
    } else {
      moved = std::max(moved, d);
    }
  }
  // A quarter turn about (0.5, 0.5) moves the sphere's centre by 0.2 * sqrt(2).
  EXPECT_GT(moved, 0.2);
  EXPECT_EQ(s.triangles().size(), before.triangles().size());
}

TEST(AdvectMesh, HandsBackTheOldPositionsWithoutChangingTheStep) {
  SurfaceMesh a = make_icosphere({0.7, 0.5, 0.5}, 0.1, 0.05, kFirstLiquid);
  a.append(make_box({0.1, 0.1, 0.1}, {0.2, 0.2, 0.2}, 0.1, kSolid));
  SurfaceMesh b = a;
  const Spin u;
  advect_mesh(a, u, 0.0, 0.01);
  std::vector<Vec3> old = {Vec3::Ones()};  // a buffer of the wrong size is resized
  advect_mesh(b, u, 0.0, 0.01, &old);
  EXPECT_EQ(a.positions(), b.positions());
  const SurfaceMesh start = [] {
    SurfaceMesh s = make_icosphere({0.7, 0.5, 0.5}, 0.1, 0.05, kFirstLiquid);
    s.append(make_box({0.1, 0.1, 0.1}, {0.2, 0.2, 0.2}, 0.1, kSolid));
    return s;
  }();
  EXPECT_EQ(old, start.positions());
}

}  // namespace
}  // namespace meniscus::tracker
