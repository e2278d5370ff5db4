// Analytic fields: curl noise is divergence-free and tangential at the walls; the Enright
// field reverses itself; rotation is rigid.
#include <gtest/gtest.h>

#include <cmath>

#include "tracker/advect_mesh.hpp"
#include "tracker/fluid/analytic_fields.hpp"

namespace meniscus::fluid {
namespace {

const Aabb kUnit = [] {
  Aabb b;
  b.extend(Vec3::Zero());
  b.extend(Vec3::Ones());
  return b;
}();

// Central-difference divergence and the largest velocity-gradient entry at x.
std::pair<double, double> divergence(const tracker::VelocityField& u, const Vec3& x, double t) {
  const double e = 1e-5;
  double div = 0, grad = 0;
  for (int a = 0; a < 3; ++a) {
    const Vec3 d = Vec3::Unit(a) * e;
    const Vec3 du = (u.at(x + d, t) - u.at(x - d, t)) / (2 * e);
    div += du[a];
    grad = std::max(grad, du.cwiseAbs().maxCoeff());
  }
  return {div, grad};
}

TEST(CurlNoise, DivergenceFreeEverywhereIncludingTheWallRamp) {
  CurlNoiseOptions o;
  o.seed = 11;
  const CurlNoiseField u(kUnit, o);
  std::uint64_t s = 3;
  auto next = [&s] { return (s = s * 6364136223846793005ULL + 1442695040888963407ULL) / 18446744073709551616.0; };
  for (int i = 0; i < 200; ++i) {
    // Half the samples inside the wall ramp, half in the interior.
    const Vec3 x = i % 2 ? Vec3(next(), next(), next()) : Vec3(0.01 + 0.08 * next(), next(), next());
    const auto [div, grad] = divergence(u, x, 0.3);
    EXPECT_LT(std::abs(div), 1e-5 * std::max(1.0, grad)) << "at " << x.transpose();
  }
}

TEST(CurlNoise, TangentialAtTheWallsAndSeeded) {
  CurlNoiseOptions o;
  const CurlNoiseField u(kUnit, o), same(kUnit, o);
  o.seed = 2;
  const CurlNoiseField other(kUnit, o);
  for (double y : {0.2, 0.5, 0.8}) {
    EXPECT_NEAR(u.at({0.0, y, 0.4}, 0.0).x(), 0.0, 1e-12);
    EXPECT_NEAR(u.at({0.6, 1.0, y}, 0.0).y(), 0.0, 1e-12);
    EXPECT_NEAR(u.at({y, 0.3, 0.0}, 0.0).z(), 0.0, 1e-12);
  }
  const Vec3 p(0.4, 0.5, 0.6);
  EXPECT_EQ(u.at(p, 0.5), same.at(p, 0.5));
  EXPECT_GT((u.at(p, 0.5) - other.at(p, 0.5)).norm(), 1e-3);
  EXPECT_GT(u.at(p, 0.5).norm(), 0.05);  // it does move things
}

TEST(Enright, FlowReversesAtThePeriod) {
  const EnrightField u(kUnit, 3.0);
  const Vec3 start(0.35, 0.35, 0.35);
  Vec3 x = start;
  const int steps = 600;
  double far = 0;
  for (int i = 0; i < steps; ++i) {
    x = tracker::rk3_step(u, x, i * 3.0 / steps, 3.0 / steps);
    far = std::max(far, (x - start).norm());
  }
  EXPECT_GT(far, 0.1);
  EXPECT_LT((x - start).norm(), 1e-5);
}

TEST(Enright, DivergenceFree) {
  const EnrightField u(kUnit, 3.0);
  for (double c : {0.1, 0.3, 0.55, 0.9}) {
    EXPECT_LT(std::abs(divergence(u, Vec3(c, 1 - c, 0.5 * c + 0.2), 0.4).first), 1e-6);
  }
}

TEST(Rotation, RigidAboutItsAxis) {
  const RotationField u(Vec3(0.5, 0.5, 0.5), Vec3(0, 0, 2), 2.0);
  EXPECT_NEAR((u.at(Vec3(1.0, 0.5, 0.1), 0) - Vec3(0, M_PI * 0.5, 0)).norm(), 0.0, 1e-14);
  EXPECT_EQ(u.at(Vec3(0.5, 0.5, 0.9), 0), Vec3::Zero());
}

TEST(Zones, StrainIsDivergenceFreeAndZonesKeepToTheirBoxesAndTimes) {
  FlowZone push;
  push.box.extend(Vec3(0, 0, 0));
  push.box.extend(Vec3(0.5, 1, 1));
  push.velocity = Vec3(0.25, 0, 0);
  push.end = 0.4;
  FlowZone stretch;
  stretch.box.extend(Vec3(0.5, 0, 0));
  stretch.box.extend(Vec3(1, 1, 1));
  stretch.center = Vec3(0.75, 0.5, 0.5);
  stretch.axis = Vec3(0, 2, 0);  // normalized by the field
  stretch.rate = 0.8;
  const ZonesField u({push, stretch});
  EXPECT_EQ(u.at(Vec3(0.2, 0.5, 0.5), 0.1), Vec3(0.25, 0, 0));
  EXPECT_EQ(u.at(Vec3(0.2, 0.5, 0.5), 0.5), Vec3::Zero());  // after the push ends
  EXPECT_EQ(u.at(Vec3(1.5, 0.5, 0.5), 0.1), Vec3::Zero());  // outside every zone
  const Vec3 v = u.at(Vec3(0.8, 0.6, 0.5), 0.0);           // stretches along y, thins in x, z
  EXPECT_NEAR(v.y(), 0.8 * 0.1, 1e-12);
  EXPECT_NEAR(v.x(), -0.4 * 0.05, 1e-12);
  EXPECT_LT(std::abs(divergence(u, Vec3(0.7, 0.3, 0.6), 0.0).first), 1e-9);
}

}  // namespace
}  // namespace meniscus::fluid
