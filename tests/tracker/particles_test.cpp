// §7 particles: debris becomes particles of its volume, they move by the flow or ballistically,
// and rejoin their liquid.
#include <gtest/gtest.h>

#include <cmath>

#include "base/binary_stream.hpp"
#include "tracker/fluid/analytic_fields.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/regional_level_set.hpp"
#include "tracker/surface_tracker.hpp"

namespace meniscus::tracker {
namespace {

struct Still final : VelocityField {
  Vec3 at(const Vec3&, double) const override { return Vec3::Zero(); }
};

TrackerOptions options_with_h(double h) {
  TrackerOptions o;
  o.h = h;
  return o;
}

TEST(Particles, DebrisBecomesAParticleOfItsVolumeAndTheLiquidKeepsIt) {
  const double h = 0.02;
  SurfaceMesh s = make_icosphere({0.5, 0.5, 0.5}, 0.2, 0.02, kFirstLiquid);
  s.append(make_icosphere({0.9, 0.85, 0.8}, 0.004, 0.01, kFirstLiquid + 1));  // under half of h
  SurfaceTracker tracker(s, std::nullopt, options_with_h(h));
  const double before = tracker.liquid_volumes()[kFirstLiquid + 1];
  tracker.improve_and_convert();
  // The quality pass shrinks the piece first (its edges are far below min_edge); what debris
  // removal takes out of S is then the particle's volume.
  const StageVolumes change = tracker.take_volume_changes()[kFirstLiquid + 1];
  const double drop_volume = -change.cleanup;
  EXPECT_GT(drop_volume, 0.5 * before);
  EXPECT_EQ(tracker.mesh().material_mesh(kFirstLiquid + 1).triangles.size(), 0u) << "the piece left S";
  ASSERT_EQ(tracker.particles().size(), 1u);
  const Particle& p = tracker.particles()[0];
  EXPECT_EQ(p.material, kFirstLiquid + 1);
  EXPECT_NEAR(particle_volume(p), drop_volume, 1e-12 * drop_volume + 1e-18);
  EXPECT_LT((p.position - Vec3(0.9, 0.85, 0.8)).norm(), 0.004);
  EXPECT_NEAR(tracker.liquid_volumes()[kFirstLiquid + 1], before + change.quality, 1e-9 * before)
      << "nothing lost but the quality pass's change";
  const ParticleStats st = tracker.take_particle_stats();
  EXPECT_EQ(st.spawned, 1);
  EXPECT_EQ(tracker.extract().particles.size(), 1u);

  // Off, debris is deleted as before.
  TrackerOptions off = options_with_h(h);
  off.particles.enabled = false;
  SurfaceTracker deleting(s, std::nullopt, off);
  deleting.improve_and_convert();
  EXPECT_TRUE(deleting.particles().empty());
}

TEST(Particles, BallisticParticlesReachTheirTerminalVelocityWithBuoyancy) {
  ParticleOptions o;
  o.ballistic = true;
  o.gravity = {0, -9.81, 0};
  o.drag = 4.0;
  o.density = {0.0, 1.2, 1000.0};  // solid, air, water
  std::vector<Particle> ps{{Vec3(0, 100, 0), Vec3::Zero(), 0.001, kFirstLiquid}};
  ParticleStats st;
  const Still still;
  const double dt = 1e-3;
  for (int i = 0; i < 2000; ++i) {
    advance_particles(ps, still, i * dt, dt, o, [](const Vec3&) { return kAir; }, st);
  }
  // dv/dt = g' - k v: v(t) = g'/k (1 - exp(-k t)), g' = g (1 - 1.2/1000).
  const double g = 9.81 * (1 - 1.2 / 1000), expected = g / 4.0 * (1 - std::exp(-4.0 * 2.0));
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_NEAR(-ps[0].velocity.y(), expected, 0.01 * expected);
  EXPECT_NEAR(ps[0].velocity.x(), 0.0, 1e-12);

  // An air bubble in water rises.
  std::vector<Particle> bubble{{Vec3::Zero(), Vec3::Zero(), 0.001, kAir}};
  o.density = {0.0, 1.2, 1000.0};
  for (int i = 0; i < 100; ++i) {
    advance_particles(bubble, still, i * dt, dt, o, [](const Vec3&) { return kFirstLiquid; }, st);
  }
  EXPECT_GT(bubble[0].velocity.y(), 0.0);
}

TEST(Particles, ParticlesDoNotEnterTheContainersWalls) {
  ParticleOptions o;
  o.ballistic = true;
  o.drag = 0.5;
  o.solid_distance = [](const Vec3& x) { return x.y(); };  // a floor: solid below y = 0
  o.solid_normal = [](const Vec3&) { return Vec3(0, 1, 0); };
  std::vector<Particle> ps{{Vec3(0, 0.05, 0), Vec3(1, -1, 0), 0.001, kFirstLiquid}};
  ParticleStats st;
  const Still still;
  for (int i = 0; i < 500; ++i) advance_particles(ps, still, i * 1e-3, 1e-3, o, nullptr, st);
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_GE(ps[0].position.y(), 0.0);
  EXPECT_GT(ps[0].position.x(), 0.1) << "it slides along the floor";
}

TEST(Particles, KinematicParticlesFollowTheFlowAndLeaveWithTheDomain) {
  const fluid::RotationField spin(Vec3(0.5, 0.5, 0.5), Vec3(0, 0, 1), 1.0);
  ParticleOptions o;
  o.domain.extend(Vec3::Zero());
  o.domain.extend(Vec3::Ones());
  std::vector<Particle> ps{{Vec3(0.8, 0.5, 0.5), Vec3::Zero(), 0.001, kFirstLiquid},
                           {Vec3(0.95, 0.9, 0.5), Vec3(1, 0, 0), 0.001, kFirstLiquid}};
  ParticleStats st;
  const int n = 400;
  for (int i = 0; i < n; ++i) advance_particles(ps, spin, double(i) / n, 1.0 / n, o, nullptr, st);
  // The first went round once; the second's circle leaves the unit box, so it went with it.
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_LT((ps[0].position - Vec3(0.8, 0.5, 0.5)).norm(), 1e-3);
  EXPECT_EQ(st.left, 1);
  EXPECT_GT(st.left_volume, 0.0);
}

TEST(Particles, AParticleInItsOwnLiquidRejoinsIt) {
  TrackerOptions o = options_with_h(0.02);
  o.particles.absorb = true;
  SurfaceTracker tracker(make_icosphere({0.5, 0.5, 0.5}, 0.2, 0.02, kFirstLiquid), std::nullopt, o);
  tracker.resolve_topology();  // the pass's field says where the liquid is
  tracker.add_particles({{Vec3(0.5, 0.5, 0.5), Vec3::Zero(), 0.003, kFirstLiquid},       // inside its liquid
                         {Vec3(0.5, 0.5, 0.5), Vec3::Zero(), 0.003, kFirstLiquid + 1},   // inside another
                         {Vec3(0.9, 0.9, 0.9), Vec3::Zero(), 0.003, kFirstLiquid}});     // in the air
  tracker.improve_and_convert();
  ASSERT_EQ(tracker.particles().size(), 2u);
  EXPECT_EQ(tracker.particles()[0].material, kFirstLiquid + 1);
  EXPECT_EQ(tracker.particles()[1].position, Vec3(0.9, 0.9, 0.9));
  EXPECT_EQ(tracker.take_particle_stats().absorbed, 1);
}

TEST(Particles, ATinyIsolatedRegionBecomesAParticle) {
  const double h = 1.0 / 48;
  Aabb box;
  box.extend(Vec3::Zero());
  box.extend(Vec3::Ones());
  RegionalLevelSet rls(box, h);
  const int tiny = rls.add_region(kFirstLiquid + 1), big = rls.add_region(kFirstLiquid + 2);
  auto ball = [](Vec3 c, double r) { return [c, r](const Vec3& x) { return (x - c).norm() - r; }; };
  rls.initialize({{tiny, ball({0.3, 0.5, 0.5}, 1.2 * h)}, {big, ball({0.7, 0.5, 0.5}, 0.15)}});
  SurfaceTracker tracker(make_icosphere({0.5, 0.2, 0.5}, 0.1, 0.02, kFirstLiquid), std::move(rls), options_with_h(h));
  const double before = tracker.liquid_volumes()[kFirstLiquid + 1];
  tracker.improve_and_convert();
  ASSERT_EQ(tracker.particles().size(), 1u) << "the tiny region, not the big one";
  EXPECT_EQ(tracker.particles()[0].material, kFirstLiquid + 1);
  EXPECT_LT((tracker.particles()[0].position - Vec3(0.3, 0.5, 0.5)).norm(), 0.5 * h);
  EXPECT_NEAR(tracker.liquid_volumes()[kFirstLiquid + 1], before, 0.02 * before) << "its volume is the particle's";
  EXPECT_GT(tracker.liquid_volumes()[kFirstLiquid + 2], 0.9 * 4.18879 * 0.15 * 0.15 * 0.15);
}

TEST(Particles, CheckpointStateCarriesThem) {
  SurfaceTracker tracker(make_icosphere({0.5, 0.5, 0.5}, 0.2, 0.02, kFirstLiquid), std::nullopt, options_with_h(0.02));
  tracker.add_particles({{Vec3(0.1, 0.2, 0.3), Vec3(1, 2, 3), 0.004, kFirstLiquid + 1}});
  BinaryWriter out;
  tracker.save_state(out);
  SurfaceTracker restored(make_icosphere({0.5, 0.5, 0.5}, 0.1, 0.02, kFirstLiquid), std::nullopt, options_with_h(0.02));
  BinaryReader in(out.bytes());
  restored.load_state(in);
  EXPECT_EQ(in.left(), 0u);
  ASSERT_EQ(restored.particles().size(), 1u);
  EXPECT_EQ(restored.particles()[0].velocity, Vec3(1, 2, 3));
  EXPECT_EQ(restored.particles()[0].radius, 0.004);
  EXPECT_EQ(restored.mesh().positions(), tracker.mesh().positions());
}

}  // namespace
}  // namespace meniscus::tracker
