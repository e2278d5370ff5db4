// Regions that stay in the RLS in contact with S (§6.1 S+, TopologyOptions::keep_regions): the
// pass gives the liquids around a region its cavity and contours the region as S+; the frame's
// exports are closed and do not overlap; §7 turns the region into mesh by its area, without a
// jump in volume (the paper's Fig. 11).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "base/binary_stream.hpp"
#include "test_util.hpp"
#include "tracker/mesh_overlap.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/surface_tracker.hpp"
#include "tracker/volume_ledger.hpp"

namespace meniscus::tracker {
namespace {

constexpr double kH = 1.0 / 48;
constexpr MaterialId kWater = kFirstLiquid, kOil = kFirstLiquid + 1;

using testing::has_code;
using testing::sphere_volume;
using testing::unit_box;

// Water from 0.2 to 0.8 in x and z and up to 0.51 in y, and an RLS drop of `m` at c.
SurfaceTracker pool_and_drop(MaterialId m, const Vec3& c, double r, int& code, TrackerOptions o) {
  RegionalLevelSet rls(unit_box(), kH);
  code = rls.add_region(m);
  rls.initialize({{code, [c, r](const Vec3& x) { return (x - c).norm() - r; }}});
  return SurfaceTracker(make_box({0.2, 0.2, 0.2}, {0.8, 0.51, 0.8}, kH, kWater), std::move(rls), o);
}

TrackerOptions keeping() {
  TrackerOptions o;
  o.h = kH;
  o.topology_options.keep_regions = true;
  return o;
}

// The frame as exported: every material closed and valid, no two overlapping by more than 0.1%
// of the smaller; returns each material's volume.
std::map<MaterialId, double> check_frame(const SurfaceTracker& tracker, const std::string& when) {
  const SurfaceMesh frame = tracker.extract().as_mesh();
  const MeshReport rep = validate(frame);
  EXPECT_TRUE(rep.ok()) << when << ": " << rep.first_defect();
  std::map<MaterialId, double> v = material_volumes(frame);
  double smallest = INFINITY;
  for (const auto& [m, x] : v) smallest = std::min(smallest, x);
  const MeshOverlap ov = measure_overlap(frame, unit_box(), kH, kH / 10);
  EXPECT_EQ(ov.deep, 0) << when;
  EXPECT_LT(ov.volume, 1e-3 * smallest) << when;
  return v;
}

TEST(AttachedRegions, AnOilDropInTheWaterSurfaceStaysInTheRlsWithItsCavityInS) {
  const double r = 0.1;
  int code = 0;
  SurfaceTracker tracker = pool_and_drop(kOil, {0.5, 0.51, 0.5}, r, code, keeping());
  const TopologyStats st = tracker.resolve_topology(nullptr, 0.0);
  EXPECT_EQ(st.coupled_regions, 1);
  EXPECT_EQ(st.staying_regions, 1);
  EXPECT_EQ(st.absorbed_regions, 0);
  ASSERT_TRUE(has_code(*tracker.rls(), code));
  EXPECT_TRUE(tracker.rls()->region(code).attached);
  // After the pass S holds the drop's S+ as a material of its own, closed like the others.
  const MeshReport pass = validate(tracker.mesh());
  ASSERT_TRUE(pass.ok()) << pass.first_defect();
  ASSERT_EQ(pass.materials.size(), 2u);
  EXPECT_TRUE(is_region_surface(pass.materials[1].material));
  const auto after_pass = check_frame(tracker, "after the pass");
  ASSERT_EQ(after_pass.size(), 2u);
  const double box = 0.6 * 0.31 * 0.6;
  EXPECT_NEAR(after_pass.at(kOil), sphere_volume(r), 0.05 * sphere_volume(r));
  EXPECT_NEAR(after_pass.at(kWater), box - 0.5 * sphere_volume(r), 0.03 * sphere_volume(r));
  // The quality pass keeps S+ on its cavity; then S+ leaves S, and S is water with a dent.
  tracker.improve_and_convert();
  const MeshReport water = validate(tracker.mesh());
  ASSERT_TRUE(water.ok()) << water.first_defect();
  ASSERT_EQ(water.materials.size(), 1u);
  EXPECT_EQ(water.materials[0].material, kWater);
  EXPECT_TRUE(tracker.rls()->region(code).attached);
  const auto after_quality = check_frame(tracker, "after the quality pass");
  for (const auto& [m, v] : after_pass) EXPECT_NEAR(after_quality.at(m), v, 5e-3 * v) << m;
  const auto counted = tracker.liquid_volumes();
  for (const auto& [m, v] : after_quality) EXPECT_NEAR(counted.at(m), v, 1e-9) << m;
}

TEST(AttachedRegions, ADropMeetingItsOwnLiquidStillJoinsIt) {
  int code = 0;
  SurfaceTracker tracker = pool_and_drop(kWater, {0.5, 0.51 + 0.1, 0.5}, 0.12, code, keeping());
  const TopologyStats st = tracker.resolve_topology(nullptr, 0.0);
  EXPECT_EQ(st.staying_regions, 0);
  EXPECT_EQ(st.absorbed_regions, 1);
  EXPECT_FALSE(has_code(*tracker.rls(), code));
}

// A vortex about the z axis through c (divergence free: u = curl of a Gaussian stream
// function), turning an RLS drop centred there in place while it stirs the water surface.
struct Vortex final : VelocityField {
  Vec3 c;
  explicit Vortex(const Vec3& centre) : c(centre) {}
  Vec3 at(const Vec3& x, double) const override {
    constexpr double a = 0.015, s2 = 0.01;  // strength, sigma^2
    const double dx = x.x() - c.x(), dy = x.y() - c.y(), g = a * std::exp(-(dx * dx + dy * dy) / s2);
    return Vec3(2 * dy / s2 * g, -2 * dx / s2 * g, 0);
  }
};

TEST(AttachedRegions, ADropTurningInTheStirredSurfaceStaysAttachedFrameAfterFrame) {
  const double r = 0.08;
  const Vec3 c(0.5, 0.47, 0.5);
  int code = 0;
  SurfaceTracker tracker = pool_and_drop(kOil, c, r, code, keeping());
  const Vortex u(c);
  std::map<MaterialId, double> first;
  for (int frame = 0; frame < 8; ++frame) {
    for (int s = 0; s < 2; ++s) tracker.advance(u, (2 * frame + s) * 0.01, 0.01);
    const TopologyStats st = tracker.resolve_topology(&u, (2 * frame + 2) * 0.01);
    tracker.improve_and_convert(&u, (2 * frame + 2) * 0.01);
    ASSERT_TRUE(has_code(*tracker.rls(), code)) << "frame " << frame;
    EXPECT_EQ(st.absorbed_regions, 0) << "frame " << frame;
    const auto v = check_frame(tracker, "frame " + std::to_string(frame));
    if (frame == 0) first = v;
    for (const auto& [m, x] : first) EXPECT_NEAR(v.at(m), x, 0.02 * x) << "frame " << frame << ", material " << m;
  }
  EXPECT_TRUE(tracker.rls()->region(code).attached);
}

// §7 condition 1: the attached drop's area passes max_area, and it joins S with the S+ the
// frame exported, so the oil's volume does not jump (Fig. 11 asks for below 0.5%).
TEST(AttachedRegions, ALargeAttachedDropBecomesMeshWithoutAJump) {
  const double r = 0.1;  // area 4 pi r^2 = 290 h^2
  int code = 0;
  TrackerOptions o = keeping();
  o.interconversion.enabled = true;
  o.interconversion.max_area = 250;
  SurfaceTracker tracker = pool_and_drop(kOil, {0.5, 0.51, 0.5}, r, code, o);
  tracker.resolve_topology(nullptr, 0.0);
  const std::map<MaterialId, double> before = tracker.liquid_volumes();
  tracker.improve_and_convert();
  EXPECT_FALSE(has_code(*tracker.rls(), code));
  EXPECT_EQ(tracker.take_conversion_stats().to_mesh, 1);
  const MeshReport rep = validate(tracker.mesh());
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  ASSERT_EQ(rep.materials.size(), 2u);
  const auto after = check_frame(tracker, "after the conversion");
  EXPECT_NEAR(after.at(kOil), before.at(kOil), 5e-3 * before.at(kOil));
  EXPECT_NEAR(after.at(kWater), before.at(kWater), 5e-3 * before.at(kOil));
}

// A divergence-free flow that flattens everything onto the plane y = 0.51 about x = z = 0.5.
struct Flatten final : VelocityField {
  Vec3 at(const Vec3& x, double) const override { return 2.0 * Vec3(x.x() - 0.5, -2 * (x.y() - 0.51), x.z() - 0.5); }
};

// An attached drop spreading on the water surface (Fig. 11): the frame in which it turned into
// mesh (-1: none in ten frames), and its liquid's volume before and after that conversion.
struct Spread {
  int frame = -1;
  double before = 0, after = 0;
};

Spread spread_drop(double min_feature) {
  int code = 0;
  TrackerOptions o = keeping();
  o.interconversion.enabled = true;
  o.interconversion.max_area = 230;  // the drop starts at 185 h^2
  o.interconversion.min_feature = min_feature;
  RegionalLevelSet rls(unit_box(), kH);
  code = rls.add_region(kOil);
  rls.initialize({{code, [](const Vec3& x) { return (x - Vec3(0.5, 0.51, 0.5)).norm() - 0.08; }}});
  SurfaceTracker tracker(make_box({0.3, 0.2, 0.3}, {0.7, 0.51, 0.7}, kH, kWater), std::move(rls), o);
  const Flatten u;
  const double dt = 0.0125;
  Spread out;
  for (int frame = 0; frame < 10 && out.frame < 0; ++frame) {
    for (int s = 0; s < 2; ++s) tracker.advance(u, (2 * frame + s) * dt, dt);
    tracker.resolve_topology(&u, (2 * frame + 2) * dt);
    const double before = tracker.liquid_volumes().at(kOil);
    tracker.improve_and_convert(&u, (2 * frame + 2) * dt);
    check_frame(tracker, "frame " + std::to_string(frame));
    if (tracker.take_conversion_stats().to_mesh == 0) {
      EXPECT_TRUE(has_code(*tracker.rls(), code)) << "frame " << frame;
      continue;
    }
    out = {frame, before, tracker.liquid_volumes().at(kOil)};
    EXPECT_FALSE(has_code(*tracker.rls(), code));
    const MeshReport rep = validate(tracker.mesh());
    EXPECT_TRUE(rep.ok()) << rep.first_defect();
  }
  return out;
}

// §7 condition 1: it turns into mesh in the frame its area passes max_area, with its S+, so its
// volume does not jump (the issue asks for below 0.5%).
TEST(AttachedRegions, ASpreadingDropTurnsIntoMeshOnceItsAreaPassesTheLimit) {
  const Spread s = spread_drop(1.0);  // a lens down to one h thick may become mesh
  EXPECT_GT(s.frame, 0) << "it spreads for a while first";
  EXPECT_NEAR(s.after, s.before, 5e-3 * s.before) << "the jump at the conversion";
}

// ... but not while it is thinner than the 2h cells hold (F below min_feature h): type-1
// remeshing would erase the lens.
TEST(AttachedRegions, AThinLensStaysInTheRls) { EXPECT_EQ(spread_drop(4.0).frame, -1); }

// A checkpoint between frames carries the attached flag and the S+, so a resumed run exports
// the same frame; a damaged S+ is an error.
TEST(AttachedRegions, TheCheckpointStateCarriesThemAndTheirSurfaces) {
  int code = 0;
  SurfaceTracker tracker = pool_and_drop(kOil, {0.5, 0.51, 0.5}, 0.1, code, keeping());
  tracker.resolve_topology(nullptr, 0.0);
  tracker.improve_and_convert();
  BinaryWriter out;
  tracker.save_state(out);
  int other = 0;
  SurfaceTracker restored = pool_and_drop(kOil, {0.3, 0.3, 0.3}, 0.05, other, keeping());
  BinaryReader in(out.bytes());
  restored.load_state(in);
  EXPECT_EQ(in.left(), 0u);
  EXPECT_TRUE(restored.rls()->region(code).attached);
  const FrameSurfaces a = tracker.extract(), b = restored.extract();
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(a.materials[i].positions, b.materials[i].positions);
    EXPECT_EQ(a.materials[i].triangles, b.materials[i].triangles);
  }
  std::vector<std::uint8_t> bytes = out.bytes();
  bytes.resize(bytes.size() - 8);  // the last S+ triangle cut short
  BinaryReader cut(bytes);
  EXPECT_THROW(restored.load_state(cut), std::runtime_error);
}

}  // namespace
}  // namespace meniscus::tracker
