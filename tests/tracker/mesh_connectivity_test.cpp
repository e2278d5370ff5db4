// The connectivity layer: edges, fans, boundary loops, components, the local check, and the
// edit journal that rolls a patch back to exactly the state before it.
#include <gtest/gtest.h>

#include "tracker/mesh_connectivity.hpp"
#include "tracker/primitive_meshes.hpp"

namespace meniscus::tracker {
namespace {

// Two closed tetrahedra sharing apex 0 only: a bowtie vertex with two fans.
SurfaceMesh bowtie() {
  SurfaceMesh s;
  const MaterialId m = kFirstLiquid;
  const int o = s.add_vertex(Vec3::Zero(), m);
  for (double sign : {1.0, -1.0}) {
    const int a = s.add_vertex(sign * Vec3(1, 0, 0), m), b = s.add_vertex(sign * Vec3(0, 1, 0), m);
    const int c = s.add_vertex(sign * Vec3(0, 0, 1), m);
    s.add_triangle(o, b, a, m);
    s.add_triangle(o, a, c, m);
    s.add_triangle(o, c, b, m);
    s.add_triangle(a, b, c, m);
  }
  return s;
}

std::vector<int> all_vertices(const MeshConnectivity& c) {
  std::vector<int> v(c.vertex_count());
  for (int i = 0; i < c.vertex_count(); ++i) v[i] = i;
  return v;
}

TEST(MeshConnectivity, EdgesOfAClosedSphereAreManifold) {
  const SurfaceMesh s = make_icosphere(Vec3::Zero(), 1.0, 0.3, kFirstLiquid);
  const MeshConnectivity c(s);
  for (int t = 0; t < c.triangle_slots(); ++t) {
    const auto& v = c.triangle(t);
    for (int k = 0; k < 3; ++k) {
      const EdgeTriangles e = c.edge(v[k], v[(k + 1) % 3]);
      EXPECT_TRUE(e.manifold());
      EXPECT_EQ(e.forward, t);
    }
  }
  EXPECT_FALSE(validate_around(c, s.positions(), all_vertices(c)).any());
  // Icosphere vertices have five or six neighbours.
  const auto ring = c.one_ring(0);
  EXPECT_GE(ring.size(), 5u);
  EXPECT_LE(ring.size(), 6u);
  EXPECT_TRUE(std::is_sorted(ring.begin(), ring.end()));
}

TEST(MeshConnectivity, BowtieVertexHasTwoFans) {
  const SurfaceMesh s = bowtie();
  const MeshConnectivity c(s);
  const auto fans = c.fans(0);
  ASSERT_EQ(fans.size(), 2u);
  EXPECT_EQ(fans[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(fans[1], (std::vector<int>{4, 5, 6}));
  const ManifoldDefects d = validate_around(c, s.positions(), all_vertices(c));
  EXPECT_EQ(d.nonmanifold_vertices, 1);
  EXPECT_EQ(d.boundary_edges, 0);
  EXPECT_EQ(d.first(), "a non-manifold vertex");
  EXPECT_EQ(c.fans(1).size(), 1u);
}

TEST(MeshConnectivity, ComponentsJoinAcrossEdgesOnly) {
  const SurfaceMesh s = bowtie();
  const auto tri = triangle_components(MeshConnectivity(s));
  EXPECT_EQ(tri, (std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1}));
  // Through the shared vertex the two tetrahedra are one vertex component.
  const auto vert = vertex_components(s);
  for (int v : vert) EXPECT_EQ(v, 0);
}

TEST(MeshConnectivity, BoundaryLoopsOfTwoHoles) {
  SurfaceMesh sphere = make_icosphere(Vec3::Zero(), 1.0, 0.3, kFirstLiquid);
  const int n = sphere.triangle_count();
  // Drop one triangle near each pole: two holes of three edges each.
  int top = 0, bottom = 0;
  for (int t = 0; t < n; ++t) {
    const auto& v = sphere.triangles()[t].v;
    const double z = (sphere.positions()[v[0]] + sphere.positions()[v[1]] + sphere.positions()[v[2]]).z();
    const auto& tv = sphere.triangles()[top].v;
    const auto& bv = sphere.triangles()[bottom].v;
    if (z > (sphere.positions()[tv[0]] + sphere.positions()[tv[1]] + sphere.positions()[tv[2]]).z()) top = t;
    if (z < (sphere.positions()[bv[0]] + sphere.positions()[bv[1]] + sphere.positions()[bv[2]]).z()) bottom = t;
  }
  int index = 0;
  sphere.remove_triangles([&](const Triangle&) {
    const bool drop = index == top || index == bottom;
    ++index;
    return drop;
  });
  const auto loops = boundary_loops(sphere);
  ASSERT_EQ(loops.size(), 2u);
  for (const auto& l : loops) EXPECT_EQ(l.size(), 3u);
  const MeshConnectivity c(sphere);
  EXPECT_EQ(validate_around(c, sphere.positions(), all_vertices(c)).boundary_edges, 6);
}

TEST(MeshConnectivity, RollbackRestoresIncidenceExactly) {
  const SurfaceMesh s = make_icosphere(Vec3::Zero(), 1.0, 0.3, kFirstLiquid);
  MeshConnectivity c(s);
  const MeshConnectivity before = c;
  c.begin_patch();
  // Split triangle 0 at a new centre vertex, and remove triangle 1.
  const auto t0 = c.triangle(0);
  const int m = c.add_vertex();
  c.set_triangle(0, {t0[0], t0[1], m});
  c.add_triangle({t0[1], t0[2], m});
  c.add_triangle({t0[2], t0[0], m});
  c.remove_triangle(1);
  EXPECT_EQ(c.vertex_count(), before.vertex_count() + 1);
  EXPECT_FALSE(c.alive(1));
  c.rollback_patch();
  ASSERT_EQ(c.vertex_count(), before.vertex_count());
  ASSERT_EQ(c.triangle_slots(), before.triangle_slots());
  for (int t = 0; t < c.triangle_slots(); ++t) {
    EXPECT_TRUE(c.alive(t));
    EXPECT_EQ(c.triangle(t), before.triangle(t));
  }
  for (int v = 0; v < c.vertex_count(); ++v) {
    auto a = c.triangles_at(v), b = before.triangles_at(v);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << "vertex " << v;
  }
  EXPECT_FALSE(c.patch_open());
}

TEST(MeshConnectivity, LocalCheckSeesAFlippedTriangle) {
  SurfaceMesh s = make_icosphere(Vec3::Zero(), 1.0, 0.3, kFirstLiquid);
  MeshConnectivity c(s);
  const auto t = c.triangle(5);
  c.set_triangle(5, {t[0], t[2], t[1]});
  const ManifoldDefects far = validate_around(c, s.positions(), std::vector<int>{});
  EXPECT_FALSE(far.any());
  const ManifoldDefects near = validate_around(c, s.positions(), std::vector<int>{t[0]});
  EXPECT_EQ(near.misoriented_edges, 2);
  EXPECT_EQ(near.first(), "an inconsistently oriented edge");
}

}  // namespace
}  // namespace meniscus::tracker
