// Volume restoration (tracker/volume_restoration): each material reaches its target by moving
// its free surface only; contacts stay where they are, and the offset is bounded.
#include <gtest/gtest.h>

#include "base/binary_stream.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/surface_tracker.hpp"
#include "tracker/volume_ledger.hpp"
#include "tracker/volume_restoration.hpp"

namespace meniscus::tracker {
namespace {

constexpr MaterialId kWater = kFirstLiquid, kOil = kFirstLiquid + 1;

TEST(VolumeRestoration, ReachesTheTargetByMovingTheFreeSurface) {
  SurfaceMesh s = make_icosphere({0.5, 0.5, 0.5}, 0.2, 0.02, kWater);
  const double v = material_volumes(s).at(kWater);
  const auto moved = restore_volumes(s, {{kWater, 1.03 * v}}, 0.05);
  EXPECT_NEAR(material_volumes(s).at(kWater), 1.03 * v, 1e-5 * v);
  EXPECT_NEAR(moved.at(kWater), 0.2 * (std::cbrt(1.03) - 1), 1e-4) << "a sphere grows by its radius";
  EXPECT_TRUE(validate(s).ok());
}

TEST(VolumeRestoration, ContactsStayAndTheOffsetIsBounded) {
  SurfaceMesh s = make_box({0.3, 0.3, 0.3}, {0.5, 0.7, 0.7}, 0.05, kWater);
  s.append(make_box({0.5, 0.3, 0.3}, {0.7, 0.7, 0.7}, 0.05, kOil));
  std::vector<Vec3> contact;
  for (const Vec3& p : s.positions()) {
    if (p.x() == 0.5) contact.push_back(p);
  }
  ASSERT_FALSE(contact.empty());
  const auto v = material_volumes(s);
  const auto moved = restore_volumes(s, {{kWater, 2 * v.at(kWater)}}, 0.01);
  EXPECT_DOUBLE_EQ(moved.at(kWater), 0.01) << "bounded";
  EXPECT_FALSE(moved.count(kOil)) << "no target, no move";
  EXPECT_NEAR(material_volumes(s).at(kOil), v.at(kOil), 1e-15);
  int on_contact = 0;
  for (const Vec3& p : s.positions()) on_contact += p.x() == 0.5;
  EXPECT_EQ(on_contact, static_cast<int>(contact.size())) << "the contact's vertices did not move";
  EXPECT_GT(material_volumes(s).at(kWater), v.at(kWater));
}

TEST(VolumeRestoration, TheSurfaceByAWallStays) {
  SurfaceMesh s = make_icosphere({0.5, 0.5, 0.5}, 0.2, 0.02, kWater);
  const auto floor = [](const Vec3& x) { return x.y() - 0.32; };  // a wall below y = 0.32
  const double v = material_volumes(s).at(kWater);
  restore_volumes(s, {{kWater, 1.03 * v}}, 0.05, floor);
  double lowest = 1;
  for (const Vec3& p : s.positions()) lowest = std::min(lowest, p.y());
  EXPECT_NEAR(lowest, 0.3, 1e-12) << "the vertices within the offset of the wall did not move";
  EXPECT_NEAR(material_volumes(s).at(kWater), 1.03 * v, 1e-4 * v) << "the rest gave the volume back";
}

TEST(VolumeRestoration, TheTrackerGivesBackWhatAPassTookAndBooksIt) {
  // Two drops of one liquid that overlap: the pass merges them (losing the overlap and what
  // contouring on the 2h cells rounds off), and restoration gives it back.
  constexpr double h = 1.0 / 64;
  SurfaceMesh s = make_icosphere({0.45, 0.5, 0.5}, 0.08, 0.7 * h, kWater);  // the lens between them counts twice
  s.append(make_icosphere({0.55, 0.5, 0.5}, 0.08, 0.7 * h, kWater));
  TrackerOptions options;
  options.h = h;
  options.mesh_quality = false;
  options.restore_volume = true;
  SurfaceTracker tracker(std::move(s), std::nullopt, options);
  const double before = tracker.liquid_volumes().at(kWater);
  const TopologyStats stats = tracker.resolve_topology();
  ASSERT_GT(stats.remesh.cells, 0);
  EXPECT_TRUE(validate(tracker.mesh()).ok()) << validate(tracker.mesh()).first_defect();
  EXPECT_NEAR(tracker.liquid_volumes().at(kWater), before, 1e-4 * before);
  const StageVolumes dv = tracker.take_volume_changes().at(kWater);
  EXPECT_LT(dv.topology, 0.0);
  EXPECT_NEAR(dv.restoration, -dv.topology, 1e-4 * before);
}

// A field that expands everything about the centre: divergence 3c, as a sampled velocity's error.
struct Expansion final : VelocityField {
  Vec3 at(const Vec3& x, double) const override { return 0.05 * (x - Vec3::Constant(0.5)); }
};

TEST(VolumeRestoration, DriftIsTakenBackEverySubstepAndTheTargetSurvivesACheckpoint) {
  constexpr double h = 1.0 / 32;
  TrackerOptions options;
  options.h = h;
  options.topology = false;
  options.mesh_quality = false;
  options.restore_volume = true;
  for (const bool drift : {false, true}) {
    options.restore_drift = drift;
    SurfaceTracker tracker(make_icosphere({0.5, 0.5, 0.5}, 0.2, 0.7 * h, kWater), std::nullopt, options);
    const double v0 = tracker.liquid_volumes().at(kWater);
    const Expansion u;
    for (int k = 0; k < 10; ++k) tracker.advance(u, 0.01 * k, 0.01);  // about +1.5% without
    const double v = tracker.liquid_volumes().at(kWater);
    const StageVolumes dv = tracker.take_volume_changes().at(kWater);
    if (!drift) {
      EXPECT_GT(v, 1.01 * v0) << "the field's divergence grows it";
      EXPECT_EQ(dv.restoration, 0.0);
      continue;
    }
    EXPECT_NEAR(v, v0, 1e-6 * v0);
    EXPECT_GT(dv.advection, 0.01 * v0);
    EXPECT_NEAR(dv.restoration, -dv.advection, 1e-6 * v0) << "booked as restoration";
    // A tracker resumed from a checkpoint aims at the same volume, not at the one it resumes with.
    BinaryWriter out;
    tracker.save_state(out);
    SurfaceTracker resumed(make_icosphere({0.5, 0.5, 0.5}, 0.1, 0.7 * h, kWater), std::nullopt, options);
    BinaryReader in(out.bytes());
    resumed.load_state(in);
    EXPECT_EQ(in.left(), 0u);
    for (int k = 0; k < 5; ++k) resumed.advance(u, 0.1 + 0.01 * k, 0.01);
    EXPECT_NEAR(resumed.liquid_volumes().at(kWater), v0, 1e-6 * v0);
  }
}

}  // namespace
}  // namespace meniscus::tracker
