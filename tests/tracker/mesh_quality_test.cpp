// Mesh quality operations (§7): every material's mesh stays closed, manifold and oriented after
// every operation; splits and flips keep the volume, collapses change it within their bound;
// the coincident copies of a contact interface stay coincident; a sheared mesh keeps its edge
// lengths in range and its angles open.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <tbb/global_control.h>

#include "tracker/advect_mesh.hpp"
#include "tracker/mesh_quality.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/velocity_field.hpp"

namespace meniscus::tracker {
namespace {

// Water around an oil drop: the water's inner shell and the drop are twins.
SurfaceMesh drop_in_water(double edge) {
  SurfaceMesh m = make_box(Vec3(0.1, 0.1, 0.1), Vec3(0.9, 0.9, 0.9), 2 * edge, kFirstLiquid);
  const SurfaceMesh drop = make_icosphere(Vec3(0.5, 0.5, 0.5), 0.25, edge, kFirstLiquid + 1);
  m.append(drop, true, kFirstLiquid);
  m.append(drop);
  return m;
}

double material_volume(const SurfaceMesh& m, MaterialId id) {
  const MaterialMesh mm = m.material_mesh(id);
  return enclosed_volume(mm.positions, mm.triangles);
}

// Every vertex of the drop has a vertex of the water at exactly its position.
int unmatched_interface_vertices(const SurfaceMesh& m) {
  std::vector<std::array<double, 3>> water;
  for (int v = 0; v < m.vertex_count(); ++v) {
    if (m.vertex_materials()[v] == kFirstLiquid) water.push_back({m.positions()[v].x(), m.positions()[v].y(), m.positions()[v].z()});
  }
  std::sort(water.begin(), water.end());
  int unmatched = 0;
  for (int v = 0; v < m.vertex_count(); ++v) {
    if (m.vertex_materials()[v] != kFirstLiquid + 1) continue;
    const std::array<double, 3> p{m.positions()[v].x(), m.positions()[v].y(), m.positions()[v].z()};
    unmatched += !std::binary_search(water.begin(), water.end(), p);
  }
  return unmatched;
}

// Jitters the vertices (twins together) by up to `amount` along each axis.
void jitter(SurfaceMesh& m, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1, 1);
  std::map<std::array<double, 3>, Vec3> moved;
  for (Vec3& x : m.mutable_positions()) {
    auto [it, fresh] = moved.try_emplace({x.x(), x.y(), x.z()}, Vec3::Zero());
    if (fresh) it->second = amount * Vec3(uni(rng), uni(rng), uni(rng));
    x += it->second;
  }
}

TEST(MeshQuality, RandomSequencesKeepEveryMaterialClosedAndManifold) {
  for (int seed = 1; seed <= 3; ++seed) {
    SurfaceMesh m = drop_in_water(0.08);
    jitter(m, 0.02, seed);  // so that every operation has candidates
    std::mt19937 rng(seed + 100);
    std::uniform_real_distribution<double> uni(-1, 1);
    MeshQualityOptions o;
    o.h = 0.08;
    o.min_edge = 0.3 + 0.4 * (uni(rng) + 1) / 2;
    o.max_edge = 1.1 + 0.6 * (uni(rng) + 1) / 2;
    o.max_volume_change = 0.05;
    o.passes = 2;
    int checked = 0;
    std::string defect;
    o.after_operation = [&](const SurfaceMesh& s) {
      ++checked;
      if (defect.empty()) {
        const auto r = validate(s);
        if (!r.ok()) defect = r.first_defect();
      }
    };
    const MeshQualityStats st = improve_mesh_quality(m, o);
    EXPECT_EQ(defect, "") << "seed " << seed;
    EXPECT_GT(st.splits + st.collapses + st.flips, 20) << "seed " << seed;
    EXPECT_GT(checked, 20);
    EXPECT_EQ(unmatched_interface_vertices(m), 0) << "seed " << seed;
  }
}

TEST(MeshQuality, SplitsAndFlipsKeepTheVolumeCollapsesStayWithinTheirBound) {
  SurfaceMesh m = drop_in_water(0.05);
  const double v0 = material_volume(m, kFirstLiquid + 1);
  MeshQualityOptions o;
  o.h = 0.05;
  o.max_edge = 0.8;  // splits almost every edge
  o.collapse = o.flip = false;
  o.smoothing = 0;
  o.passes = 1;
  const MeshQualityStats s = improve_mesh_quality(m, o);
  EXPECT_GT(s.splits, 500);
  EXPECT_NEAR(material_volume(m, kFirstLiquid + 1), v0, 1e-12);

  // Flips on the flat faces of a box whose face vertices slid within their faces: each flip
  // turns a planar quad's diagonal, which moves no volume. (On curved parts a flip moves the
  // tetrahedron between the two diagonals; max_volume_change bounds it.)
  SurfaceMesh box = make_box(Vec3(0, 0, 0), Vec3(1, 1, 1), 0.1, kFirstLiquid);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(-0.03, 0.03);
  for (Vec3& x : box.mutable_positions()) {
    for (int a = 0; a < 3; ++a) {
      const bool on_face = std::abs(x[a]) < 1e-12 || std::abs(x[a] - 1) < 1e-12;
      const int u = (a + 1) % 3, w = (a + 2) % 3;
      const bool interior = x[u] > 1e-9 && x[u] < 1 - 1e-9 && x[w] > 1e-9 && x[w] < 1 - 1e-9;
      if (on_face && interior) x[u] += uni(rng), x[w] += uni(rng);
    }
  }
  const double vb = material_volume(box, kFirstLiquid);
  MeshQualityOptions f;
  f.h = 0.1;
  f.split = f.collapse = false;
  f.smoothing = 0;
  f.passes = 1;
  const MeshQualityStats sf = improve_mesh_quality(box, f);
  EXPECT_GT(sf.flips, 20);
  EXPECT_NEAR(material_volume(box, kFirstLiquid), vb, 1e-12);
  EXPECT_TRUE(validate(box).ok()) << validate(box).first_defect();

  MeshQualityOptions c;
  c.h = 0.05;
  c.min_edge = 1.2;  // collapses many edges
  c.max_edge = 3.0;
  c.split = c.flip = false;
  c.smoothing = 0;
  c.passes = 1;
  c.max_volume_change = 0.01;
  const double v1 = material_volume(m, kFirstLiquid + 1);
  int ops = 0;
  double worst = 0, last = v1;
  c.after_operation = [&](const SurfaceMesh& s2) {
    const double v = material_volume(s2, kFirstLiquid + 1);
    worst = std::max(worst, std::abs(v - last));
    last = v;
    ++ops;
  };
  const MeshQualityStats sc = improve_mesh_quality(m, c);
  EXPECT_GT(sc.collapses, 100);
  // One operation on the drop (and its twin) changes the drop's volume by at most the bound.
  EXPECT_LE(worst, c.max_volume_change * std::pow(c.h, 3) * (1 + 1e-9));
  EXPECT_TRUE(validate(m).ok()) << validate(m).first_defect();
}

struct Shear final : VelocityField {
  Vec3 at(const Vec3& x, double) const override { return Vec3(x.y() - 0.5, 0, 0); }
};

TEST(MeshQuality, ShearedSphereKeepsEdgeLengthsInRangeAndAnglesOpen) {
  const double h = 0.04;
  SurfaceMesh m = make_icosphere(Vec3(0.5, 0.5, 0.5), 0.2, h, kFirstLiquid);
  MeshQualityOptions o;
  o.h = h;
  const double v0 = material_volume(m, kFirstLiquid);
  const Shear shear;
  for (int step = 0; step < 40; ++step) {
    advect_mesh(m, shear, 0, 0.05);  // total strain 2
    improve_mesh_quality(m, o);
  }
  ASSERT_TRUE(validate(m).ok()) << validate(m).first_defect();
  double longest = 0, shortest = 1e9, smallest_angle = 180;
  int below = 0, edges = 0;
  for (const Triangle& t : m.triangles()) {
    for (int i = 0; i < 3; ++i) {
      const Vec3 &a = m.positions()[t.v[i]], &b = m.positions()[t.v[(i + 1) % 3]], &c = m.positions()[t.v[(i + 2) % 3]];
      const double l = (a - b).norm();
      longest = std::max(longest, l), shortest = std::min(shortest, l);
      below += l < o.min_edge * h;
      ++edges;
      const Vec3 u = b - a, w = c - a;
      smallest_angle = std::min(smallest_angle, std::atan2(u.cross(w).norm(), u.dot(w)) * 180 / M_PI);
    }
  }
  std::printf("sheared sphere: edges %.3f..%.3f h (%.1f%% below %.1f h), smallest angle %.1f deg, volume %+.3f%%\n",
              shortest / h, longest / h, 100.0 * below / edges, o.min_edge, smallest_angle,
              100 * (material_volume(m, kFirstLiquid) / v0 - 1));
  EXPECT_LE(longest, o.max_edge * h * (1 + 1e-9));
  EXPECT_LT(double(below) / edges, 0.02);
  EXPECT_GT(smallest_angle, 10.0);
}

TEST(MeshQuality, PinchSplitsASingularVertex) {
  // Two tetrahedra of one material touching at one vertex.
  SurfaceMesh m;
  const auto tet = [&](const Vec3& o, double s, int apex) {
    const int base = m.vertex_count();
    const int v1 = m.add_vertex(o + Vec3(s, 0, 0), kFirstLiquid), v2 = m.add_vertex(o + Vec3(0, s, 0), kFirstLiquid),
              v3 = m.add_vertex(o + Vec3(0, 0, s), kFirstLiquid);
    const int v0 = apex >= 0 ? apex : m.add_vertex(o, kFirstLiquid);
    (void)base;
    m.add_triangle(v0, v2, v1, kFirstLiquid);
    m.add_triangle(v0, v1, v3, kFirstLiquid);
    m.add_triangle(v0, v3, v2, kFirstLiquid);
    m.add_triangle(v1, v2, v3, kFirstLiquid);
    return v0;
  };
  const int shared = tet(Vec3(0, 0, 0), 1, -1);
  // The second, mirrored through the shared vertex, built on it.
  const int b1 = m.add_vertex(Vec3(-1, 0, 0), kFirstLiquid), b2 = m.add_vertex(Vec3(0, -1, 0), kFirstLiquid),
            b3 = m.add_vertex(Vec3(0, 0, -1), kFirstLiquid);
  m.add_triangle(shared, b1, b2, kFirstLiquid);
  m.add_triangle(shared, b3, b1, kFirstLiquid);
  m.add_triangle(shared, b2, b3, kFirstLiquid);
  m.add_triangle(b1, b3, b2, kFirstLiquid);
  EXPECT_EQ(validate(m).materials[0].nonmanifold_vertices, 1);
  EXPECT_EQ(pinch_singular_vertices(m), 1);
  const auto r = validate(m);
  EXPECT_TRUE(r.ok()) << r.first_defect();
  EXPECT_EQ(r.materials[0].component_volumes.size(), 2u);
}

}  // namespace
}  // namespace meniscus::tracker

namespace meniscus::tracker {
namespace {

TEST(MeshQuality, DebrisBelowTheResolutionIsRemovedAndNothingElse) {
  SurfaceMesh s = make_icosphere({0.5, 0.5, 0.5}, 0.2, 0.02, kFirstLiquid);
  const int big = s.triangle_count();
  s.append(make_icosphere({0.9, 0.9, 0.9}, 0.004, 0.01, kFirstLiquid));      // under half of h = 0.02
  s.append(make_icosphere({0.1, 0.1, 0.1}, 0.03, 0.01, kFirstLiquid + 1));   // a real droplet
  const int droplet = s.material_mesh(kFirstLiquid + 1).triangles.size();
  EXPECT_EQ(remove_debris(s, 0.5 * 0.02), 1);
  EXPECT_EQ(s.triangle_count(), big + droplet);
  EXPECT_TRUE(validate(s).ok());
}

// The edge operations run tile by tile in parallel (tracker/quality_tiles): one thread and two
// give the same mesh, vertex for vertex, and it stays closed with its contact coincident.
TEST(MeshQuality, DoesNotDependOnTheThreadCount) {
  SurfaceMesh m = drop_in_water(0.02);
  jitter(m, 0.006, 7);
  MeshQualityOptions o;
  o.h = 0.02;  // tiles of 12 h: a few along each axis of the box
  const auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    SurfaceMesh out = m;
    const MeshQualityStats st = improve_mesh_quality(out, o);
    return std::pair{out, st};
  };
  const auto [one, s1] = run(1);
  const auto [two, s2] = run(2);
  EXPECT_GT(s1.collapses, 30);
  EXPECT_GT(s1.flips, 100);
  EXPECT_EQ(s1.fields(), s2.fields());
  ASSERT_EQ(one.vertex_count(), two.vertex_count());
  ASSERT_EQ(one.triangle_count(), two.triangle_count());
  EXPECT_TRUE(one.positions() == two.positions());
  for (int t = 0; t < one.triangle_count(); ++t) {
    ASSERT_TRUE(one.triangles()[t].v == two.triangles()[t].v && one.triangles()[t].material == two.triangles()[t].material);
  }
  EXPECT_TRUE(validate(two).ok()) << validate(two).first_defect();
  EXPECT_EQ(unmatched_interface_vertices(two), 0);
}

}  // namespace
}  // namespace meniscus::tracker
