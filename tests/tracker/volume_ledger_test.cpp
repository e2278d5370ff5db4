// The volume ledger: every change of a material's mesh volume is booked to one stage, the
// stages add up to the change, and the sampled flux measures a field's divergence.
#include <gtest/gtest.h>

#include <cmath>

#include "tracker/primitive_meshes.hpp"
#include "tracker/surface_tracker.hpp"
#include "tracker/volume_ledger.hpp"

namespace meniscus::tracker {
namespace {

// u = c (x - x0): divergence 3c everywhere.
class Expansion final : public VelocityField {
 public:
  explicit Expansion(double c) : c_(c) {}
  Vec3 at(const Vec3& x, double) const override { return c_ * (x - Vec3(0.5, 0.5, 0.5)); }

 private:
  double c_;
};

TEST(VolumeLedger, MaterialVolumesMatchEachMaterialsMesh) {
  SurfaceMesh s = make_icosphere({0.3, 0.5, 0.5}, 0.1, 0.02, kFirstLiquid);
  s.append(make_box({0.6, 0.4, 0.4}, {0.8, 0.6, 0.6}, 0.05, kFirstLiquid + 1));
  const auto v = material_volumes(s);
  ASSERT_EQ(v.size(), 2u);
  for (const auto& [m, vol] : v) {
    const MaterialMesh mm = s.material_mesh(m);
    EXPECT_NEAR(vol, enclosed_volume(mm.positions, mm.triangles), 1e-15);
  }
  EXPECT_NEAR(v.at(kFirstLiquid + 1), 0.008, 1e-12);
}

TEST(VolumeLedger, StagesAddUpToTheChangeAndTheFluxPredictsAdvection) {
  SurfaceMesh s = make_icosphere({0.5, 0.5, 0.5}, 0.1, 0.01, kFirstLiquid);
  TrackerOptions opt;
  opt.h = 0.01;
  opt.sample_flux = true;
  SurfaceTracker tracker(s, std::nullopt, opt);
  const double v0 = material_volumes(tracker.mesh()).at(kFirstLiquid);
  const Expansion u(0.1);
  const double dt = 0.01;
  for (int i = 0; i < 10; ++i) tracker.advance(u, i * dt, dt);
  tracker.resolve_topology(&u, 0.1);
  tracker.improve_and_convert();
  const double v1 = material_volumes(tracker.mesh()).at(kFirstLiquid);
  const StageVolumes c = tracker.take_volume_changes().at(kFirstLiquid);
  EXPECT_NEAR(c.total(), v1 - v0, 1e-12 * v0);
  // Uniform expansion for 0.1 s at rate 3c: V(t) = V0 exp(0.03).
  EXPECT_NEAR(c.advection, v0 * (std::exp(0.03) - 1.0), 1e-4 * v0);
  EXPECT_NEAR(c.sampled_flux, c.advection, 2e-3 * c.advection);
  EXPECT_LT(std::abs(c.quality), 1e-3 * v0);
  EXPECT_TRUE(tracker.take_volume_changes().empty()) << "a take starts anew";
}

}  // namespace
}  // namespace meniscus::tracker
