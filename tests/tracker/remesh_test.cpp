// Type-1 remeshing and stitching (§6.1, Alg. 1-2): merges, contacts that do not merge,
// inside-out folds and triple junctions, with the invariants checked after every pass.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "test_util.hpp"
#include "tracker/advect_mesh.hpp"
#include "tracker/clip_mesh.hpp"
#include "tracker/mesh_overlap.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/stitch.hpp"
#include "tracker/surface_tracker.hpp"
#include "tracker/topology_pass.hpp"
#include "tracker/triangle_grid.hpp"
#include "tracker/voxelize.hpp"

namespace meniscus::tracker {
namespace {

using testing::sphere_volume;

Aabb testing_unit_box() {
  Aabb b;
  b.extend(Vec3::Zero());
  b.extend(Vec3::Ones());
  return b;
}

constexpr double kH = 1.0 / 64;

void expect_valid(const SurfaceMesh& s, const std::string& when) {
  const MeshReport r = validate(s);
  ASSERT_TRUE(r.ok()) << when << ": " << r.first_defect();
}

// Overlap on a grid of spacing h/2 over the unit cube (tracker/mesh_overlap).
MeshOverlap overlap(const SurfaceMesh& s, double h, double depth) { return measure_overlap(s, testing_unit_box(), h, depth); }

int invalid_nodes(const SurfaceMesh& s, double h) {
  Srg g(testing_unit_box(), h);
  g.refine(mesh_band_levels(s, g, 4.0, {}));
  const Voxelization vox = voxelize(s, g);
  int n = 0;
  for (const NodeState& st : vox.states[1]) {
    n += st.kind == NodeState::Kind::self_intersecting || st.kind == NodeState::Kind::intra_intersecting;
  }
  return n;
}

// Vertices of material a that have a twin (a vertex of b at the same position).
int coincident_vertices(const SurfaceMesh& s, MaterialId a, MaterialId b) {
  std::set<std::array<double, 3>> at_b;
  for (int v = 0; v < s.vertex_count(); ++v) {
    if (s.vertex_materials()[v] == b) at_b.insert({s.positions()[v][0], s.positions()[v][1], s.positions()[v][2]});
  }
  int n = 0;
  for (int v = 0; v < s.vertex_count(); ++v) {
    if (s.vertex_materials()[v] == a) n += at_b.count({s.positions()[v][0], s.positions()[v][1], s.positions()[v][2]});
  }
  return n;
}

TEST(ClipMesh, CutsAlongCellFacesAndLeavesAnOpenBoundaryOnThem) {
  const SurfaceMesh s = make_icosphere({0.5, 0.5, 0.5}, 0.3, 0.03, kFirstLiquid);
  MarkedCells cells(Vec3::Zero(), 1.0 / 16);
  cells.insert({8, 12, 8});  // a cell the sphere's top passes through
  cells.insert({9, 12, 8});
  const ClipResult c = clip_out_cells(s, cells);
  EXPECT_GT(c.triangles_removed, 0);
  const MeshReport r = validate(c.mesh);
  ASSERT_EQ(r.materials.size(), 1u);
  EXPECT_GT(r.materials[0].boundary_edges, 0);
  EXPECT_EQ(r.materials[0].nonmanifold_edges, 0);
  EXPECT_EQ(r.materials[0].misoriented_edges, 0);
  // No kept triangle reaches into a marked cell.
  for (const Triangle& t : c.mesh.triangles()) {
    const Vec3 m = (c.mesh.positions()[t.v[0]] + c.mesh.positions()[t.v[1]] + c.mesh.positions()[t.v[2]]) / 3.0;
    EXPECT_FALSE(cells.contains(cells.cell_of(m)));
  }
}

TEST(Stitch, HoleFillingClosesOpenMeshes) {
  // The last resort: a sphere with two holes, one of them several triangles wide.
  const SurfaceMesh full = make_icosphere({0.5, 0.5, 0.5}, 0.3, 0.05, kFirstLiquid);
  SurfaceMesh s;
  for (int v = 0; v < full.vertex_count(); ++v) s.add_vertex(full.positions()[v], kFirstLiquid);
  for (int t = 0; t < full.triangle_count(); ++t) {
    const Vec3 c = (full.positions()[full.triangles()[t].v[0]] + full.positions()[full.triangles()[t].v[1]] +
                    full.positions()[full.triangles()[t].v[2]]) / 3.0;
    if (c.y() > 0.78 || c.x() > 0.79) continue;
    s.add_triangle(full.triangles()[t].v[0], full.triangles()[t].v[1], full.triangles()[t].v[2], kFirstLiquid);
  }
  ASSERT_GT(validate(s).materials[0].boundary_edges, 0);
  EXPECT_EQ(fill_mesh_holes(s), 2);
  expect_valid(s, "after filling");
}

// The pass's S for the next estimation: S itself until S changes, then what advection and the
// quality pass handed over, never a mix of two states.
TEST(KeptSurface, GivesThePassSurfaceAfterAdvectionAndReplacement) {
  SurfaceMesh s = make_icosphere({0.5, 0.5, 0.5}, 0.2, kH, kFirstLiquid);
  const SurfaceMesh pass = s;
  KeptSurface kept;
  EXPECT_EQ(kept.view(s).positions.data(), s.positions().data()) << "S itself right after a pass";
  class Drift final : public VelocityField {
   public:
    Vec3 at(const Vec3&, double) const override { return {1, 0, 0}; }
  } u;
  advect_mesh(s, u, 0, 0.01, &kept.positions);
  kept.has_positions = true;
  advect_mesh(s, u, 0.01, 0.01);
  SurfaceView v = kept.view(s);
  ASSERT_EQ(v.positions.size(), pass.positions().size());
  EXPECT_TRUE(std::equal(v.positions.begin(), v.positions.end(), pass.positions().begin()));
  EXPECT_EQ(v.triangles.data(), s.triangles().data()) << "triangles are shared until S is replaced";
  SurfaceMesh replacement = make_icosphere({0.5, 0.5, 0.5}, 0.2, 2 * kH, kFirstLiquid);
  kept.keep(std::move(s));
  s = std::move(replacement);
  v = kept.view(s);
  EXPECT_TRUE(std::equal(v.positions.begin(), v.positions.end(), pass.positions().begin()));
  ASSERT_EQ(v.triangles.size(), pass.triangles().size());
  for (size_t i = 0; i < v.triangles.size(); ++i) ASSERT_EQ(v.triangles[i].v, pass.triangles()[i].v);
  kept.forget();
  EXPECT_EQ(kept.view(s).triangles.data(), s.triangles().data());
}

TEST(Remesh, OverlappingSpheresOfOneMaterialMerge) {
  const double r = 0.2;
  SurfaceMesh s = make_icosphere({0.5 - r + 0.02, 0.5, 0.5}, r, kH, kFirstLiquid);
  s.append(make_icosphere({0.5 + r - 0.02, 0.5, 0.5}, r, kH, kFirstLiquid));
  const double before = validate(s).materials[0].volume;
  TopologyMemory memory;
  const TopologyStats st = resolve_topology(s, kH, {}, {}, memory);
  EXPECT_GT(st.complex_cells, 0);
  EXPECT_FALSE(st.remesh.reverted) << st.remesh.failure;
  expect_valid(s, "after the merge");
  const MeshReport rep = validate(s);
  ASSERT_EQ(rep.materials.size(), 1u);
  EXPECT_EQ(rep.materials[0].component_volumes.size(), 1u) << "the spheres did not merge";
  // The union's volume: two spheres minus the lens where they overlap.
  const double d = 2 * r - 0.04;
  const double lens = std::numbers::pi * (4 * r + d) * std::pow(2 * r - d, 2) / 12.0;
  const double expected = 2 * sphere_volume(r) - lens;
  EXPECT_NEAR(rep.materials[0].volume, expected, 0.02 * expected) << "before " << before;
  EXPECT_EQ(invalid_nodes(s, kH), 0) << "the overlap is still there";
}

TEST(Remesh, OverlappingSpheresOfTwoMaterialsShareAContactInterface) {
  const double r = 0.2;
  SurfaceMesh s = make_icosphere({0.5 - r + 0.02, 0.5, 0.5}, r, kH, kFirstLiquid);
  s.append(make_icosphere({0.5 + r - 0.02, 0.5, 0.5}, r, kH, kFirstLiquid + 1));
  const MeshOverlap before = overlap(s, kH, kH / 10);
  ASSERT_GT(before.deep, 0);
  TopologyMemory memory;
  const TopologyStats st = resolve_topology(s, kH, {}, {}, memory);
  EXPECT_FALSE(st.remesh.reverted) << st.remesh.failure;
  expect_valid(s, "after the contact");
  const MeshReport rep = validate(s);
  ASSERT_EQ(rep.materials.size(), 2u);
  for (const MaterialReport& m : rep.materials) {
    EXPECT_EQ(m.component_volumes.size(), 1u);
    EXPECT_NEAR(m.volume, sphere_volume(r), 0.03 * sphere_volume(r));
  }
  const MeshOverlap after = overlap(s, kH, kH / 10);
  EXPECT_LT(after.volume, 1e-3 * sphere_volume(r)) << after.nodes << " nodes inside both";
  EXPECT_EQ(after.deep, 0);
  EXPECT_GT(coincident_vertices(s, kFirstLiquid, kFirstLiquid + 1), 20) << "no shared contact interface";
}

TEST(Remesh, InsideOutFoldIsFoundAndRepaired) {
  // Push the top cap of a sphere down through its bottom: between the two, nodes are inside
  // twice or inside-out (self-intersecting states).
  SurfaceMesh s = make_icosphere({0.5, 0.5, 0.5}, 0.2, kH, kFirstLiquid);
  for (Vec3& p : s.mutable_positions()) {
    if (p.y() > 0.5 + 0.1) p.y() -= 0.3;
  }
  ASSERT_GT(invalid_nodes(s, kH), 0);
  TopologyMemory memory;
  const TopologyStats st = resolve_topology(s, kH, {}, {}, memory);
  EXPECT_GT(st.invalid_nodes, 0);
  EXPECT_FALSE(st.remesh.reverted) << st.remesh.failure;
  expect_valid(s, "after the fold");
  EXPECT_EQ(invalid_nodes(s, kH), 0);
  EXPECT_GT(validate(s).materials[0].volume, 0);
}

TEST(Remesh, ThreeMaterialsAtATripleJunctionStayClosed) {
  const double r = 0.15;
  SurfaceMesh s;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * std::numbers::pi * k / 3;
    s.append(make_icosphere({0.5 + 0.16 * std::cos(a), 0.5 + 0.16 * std::sin(a), 0.5}, r, kH, kFirstLiquid + k));
  }
  TopologyMemory memory;
  const TopologyStats st = resolve_topology(s, kH, {}, {}, memory);
  EXPECT_GT(st.complex_cells, 0);
  EXPECT_FALSE(st.remesh.reverted) << st.remesh.failure;
  expect_valid(s, "after the triple junction");
  const MeshReport rep = validate(s);
  ASSERT_EQ(rep.materials.size(), 3u);
  for (const MaterialReport& m : rep.materials) EXPECT_NEAR(m.volume, sphere_volume(r), 0.1 * sphere_volume(r));
  EXPECT_EQ(overlap(s, kH, kH / 10).deep, 0);
}

// Extensional flow about a vertical axis: stretches along y, thins towards the axis.
class StretchField final : public VelocityField {
 public:
  explicit StretchField(const Vec3& c) : c_(c) {}
  Vec3 at(const Vec3& x, double) const override {
    const Vec3 d = x - c_;
    return {-0.5 * d.x(), d.y(), -0.5 * d.z()};
  }

 private:
  Vec3 c_;
};

TEST(Remesh, DumbbellNeckStretchedThinnerThan2hSplits) {
  // Two bulbs joined by a neck of radius 1.4 h whose axis runs between lattice lines.
  const Vec3 c(0.5 + kH, 0.5, 0.5 + kH);
  const double R = 0.1, L = 0.12, neck = 1.4 * kH;
  std::vector<std::array<double, 2>> profile;
  const int n = 160;
  for (int i = 0; i <= n; ++i) {
    const double y = -L - R + (2 * (L + R)) * i / n;
    double r = 0;
    for (double yc : {-L, L}) r = std::max(r, std::sqrt(std::max(0.0, R * R - (y - yc) * (y - yc))));
    if (std::abs(y) < L) r = std::max(r, neck);
    profile.push_back({(i == 0 || i == n) ? 0.0 : r, y});
  }
  SurfaceMesh s = make_lathe(c, profile, 96, kFirstLiquid);
  expect_valid(s, "the dumbbell");
  ASSERT_EQ(validate(s).materials[0].component_volumes.size(), 1u);
  TrackerOptions opt;
  opt.h = kH;
  SurfaceTracker tracker(std::move(s), std::nullopt, opt);
  const StretchField u(c);
  double t = 0;
  int split_at = -1;
  for (int pass = 0; pass < 25 && split_at < 0; ++pass) {
    for (int k = 0; k < 2; ++k, t += 0.02) tracker.advance(u, t, 0.02);
    const TopologyStats st = tracker.resolve_topology(&u, t);
    EXPECT_FALSE(st.remesh.reverted) << st.remesh.failure;
    tracker.improve_and_convert();
    expect_valid(tracker.mesh(), "pass " + std::to_string(pass));
    if (validate(tracker.mesh()).materials[0].component_volumes.size() == 2) split_at = pass;
  }
  ASSERT_GE(split_at, 0) << "the neck never pinched off";
  // It pinched once the neck's diameter fell to about 2h (radius 1.4 h e^(-t/2)), not before.
  const double radius = neck * std::exp(-0.5 * t);
  EXPECT_LT(radius, 1.1 * kH);
  EXPECT_GT(radius, 0.6 * kH);
  const MeshReport rep = validate(tracker.mesh());
  const auto& parts = rep.materials[0].component_volumes;
  EXPECT_NEAR(parts[0], parts[1], 0.05 * parts[0]);
  EXPECT_GT(parts[0], 0.9 * sphere_volume(R));
}

}  // namespace
}  // namespace meniscus::tracker
