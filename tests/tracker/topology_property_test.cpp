// Property tests of the topology pass (§5, §6.1) with the quality pass (§7): seeded random
// sphere packings of up to five materials stirred by curl noise. After every pass every
// material's mesh is closed and manifold, nothing is NaN, no material's surface lies inside
// another material deeper than h/10, and no pass takes more than 1% of a liquid.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "tracker/fluid/analytic_fields.hpp"
#include "tracker/mesh_overlap.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/mesh_connectivity.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/surface_tracker.hpp"
#include "tracker/triangle_grid.hpp"
#include "tracker/voxelize.hpp"

namespace meniscus::tracker {
namespace {

constexpr double kH = 1.0 / 32;

Aabb unit_box() {
  Aabb b;
  b.extend(Vec3::Zero());
  b.extend(Vec3::Ones());
  return b;
}

SurfaceMesh packing(std::uint64_t seed, int materials) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::pair<Vec3, double>> placed;
  SurfaceMesh s;
  for (int tries = 0; tries < 200 && placed.size() < 6; ++tries) {
    const double r = 0.08 + 0.07 * u(rng);
    const Vec3 c(0.2 + 0.6 * u(rng), 0.2 + 0.6 * u(rng), 0.2 + 0.6 * u(rng));
    bool free = true;
    for (const auto& [pc, pr] : placed) free &= (pc - c).norm() > pr + r + 2 * kH;
    if (!free) continue;
    placed.emplace_back(c, r);
    s.append(make_icosphere(c, r, kH, kFirstLiquid + static_cast<int>(placed.size() - 1) % materials));
  }
  return s;
}

// Nodes at spacing h/2 near S that are inside two materials and farther than h/10 from
// every surface.
int deep_overlaps(const SurfaceMesh& s) { return measure_overlap(s, unit_box(), kH, kH / 10).deep; }

class TopologyProperty : public ::testing::TestWithParam<int> {};

TEST_P(TopologyProperty, InvariantsHoldAfterEveryPass) {
  const int seed = GetParam();
  const int materials = 2 + seed % 4;  // 2..5
  TrackerOptions opt;
  opt.h = kH;
  SurfaceTracker tracker(packing(seed, materials), std::nullopt, opt);
  const std::map<MaterialId, double> v0 = tracker.liquid_volumes();
  fluid::CurlNoiseOptions noise;
  noise.seed = seed;
  noise.amplitude = 0.3;
  const fluid::CurlNoiseField u(unit_box(), noise);
  double t = 0;
  const double dt = 0.02;  // about h/3 per step at the typical speed
  int remeshed = 0;
  for (int pass = 0; pass < 50; ++pass) {
    for (int s = 0; s < 2; ++s, t += dt) tracker.advance(u, t, dt);
    tracker.take_volume_changes();
    const TopologyStats st = tracker.resolve_topology(&u, t);
    remeshed += st.remesh.cells;
    const std::string when = "seed " + std::to_string(seed) + ", pass " + std::to_string(pass);
    EXPECT_FALSE(st.remesh.reverted) << when << ": " << st.remesh.failure;
    // What the pass erased past shed_erased is droplets: no liquid loses more than 1% to it.
    for (const auto& [m, dv] : tracker.take_volume_changes()) {
      EXPECT_GT(dv.topology, -0.01 * v0.at(m)) << when << ": material " << m;
    }
    tracker.improve_and_convert();
    const MeshReport r = validate(tracker.mesh());
    ASSERT_TRUE(r.ok()) << when << ": " << r.first_defect();
    for (const Vec3& p : tracker.mesh().positions()) ASSERT_TRUE(p.allFinite()) << when;
    ASSERT_EQ(deep_overlaps(tracker.mesh()), 0) << when;
  }
  EXPECT_GT(remeshed, 0) << "the flow never made a topology event";
}

// Four seeds of 50 passes: 200 topology passes in all.
INSTANTIATE_TEST_SUITE_P(Seeds, TopologyProperty, ::testing::Values(1, 2, 3, 4));

// The same packings with every other sphere an RLS region (mesh and RLS bodies of 2 to 5
// materials): regions that meet S stay in the RLS with their S+, or join S where they meet their
// own liquid (tracker/region_coupling), and the exported frame keeps the invariants after every
// pass.
class TopologyPropertyWithRls : public ::testing::TestWithParam<int> {};

TEST_P(TopologyPropertyWithRls, ExportsStayClosedAndApartAfterEveryPass) {
  const int seed = GetParam();
  const int materials = 2 + seed % 4;
  const SurfaceMesh all = packing(seed, materials);
  SurfaceMesh mesh_part;
  RegionalLevelSet rls(unit_box(), kH);
  std::vector<ImplicitRegion> regions;
  const std::vector<int> component = vertex_components(all);
  std::map<int, std::vector<int>> by_component;  // root -> triangles
  for (int t = 0; t < all.triangle_count(); ++t) by_component[component[all.triangles()[t].v[0]]].push_back(t);
  int k = 0;
  for (const auto& [root, tris] : by_component) {
    Vec3 c = Vec3::Zero();
    std::set<int> vs;
    for (int t : tris) vs.insert(all.triangles()[t].v.begin(), all.triangles()[t].v.end());
    for (int v : vs) c += all.positions()[v];
    c /= static_cast<double>(vs.size());
    const double r = (all.positions()[*vs.begin()] - c).norm();
    const MaterialId m = all.triangles()[tris[0]].material;
    if (k++ % 2 == 1) {
      const int code = rls.add_region(m);
      regions.push_back({code, [c, r](const Vec3& x) { return (x - c).norm() - r; }});
    } else {
      mesh_part.append(make_icosphere(c, r, kH, m));
    }
  }
  rls.initialize(regions);
  TrackerOptions opt;
  opt.h = kH;
  SurfaceTracker tracker(std::move(mesh_part), std::move(rls), opt);
  fluid::CurlNoiseOptions noise;
  noise.seed = seed;
  noise.amplitude = 0.3;
  const fluid::CurlNoiseField u(unit_box(), noise);
  double t = 0;
  const double dt = 0.02;
  int met = 0;
  for (int pass = 0; pass < 50; ++pass) {
    for (int s = 0; s < 2; ++s, t += dt) tracker.advance(u, t, dt);
    const TopologyStats st = tracker.resolve_topology(&u, t);
    met += st.absorbed_regions + st.staying_regions;
    const std::string when = "seed " + std::to_string(seed) + ", pass " + std::to_string(pass);
    EXPECT_FALSE(st.remesh.reverted) << when << ": " << st.remesh.failure;
    tracker.improve_and_convert();
    const MeshReport r = validate(tracker.mesh());
    ASSERT_TRUE(r.ok()) << when << ": " << r.first_defect();
    const SurfaceMesh frame = tracker.extract().as_mesh();
    const MeshReport e = validate(frame);
    ASSERT_TRUE(e.ok()) << when << ", exported: " << e.first_defect();
    for (const Vec3& p : frame.positions()) ASSERT_TRUE(p.allFinite()) << when;
    ASSERT_EQ(deep_overlaps(frame), 0) << when << ", exported";
  }
  EXPECT_GT(met, 0) << "no region ever met S";
}

INSTANTIATE_TEST_SUITE_P(Seeds, TopologyPropertyWithRls, ::testing::Values(1, 2, 3, 4));

}  // namespace
}  // namespace meniscus::tracker
