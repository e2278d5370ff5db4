// validate() finds each kind of defect, and reports component volumes of nested shells.
#include <gtest/gtest.h>

#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"

namespace meniscus::tracker {
namespace {

// A closed tetrahedron of material m, outward.
SurfaceMesh tetra(const Vec3& o, MaterialId m) {
  SurfaceMesh s;
  int a = s.add_vertex(o, m), b = s.add_vertex(o + Vec3(1, 0, 0), m);
  int c = s.add_vertex(o + Vec3(0, 1, 0), m), d = s.add_vertex(o + Vec3(0, 0, 1), m);
  s.add_triangle(a, c, b, m);
  s.add_triangle(a, b, d, m);
  s.add_triangle(a, d, c, m);
  s.add_triangle(b, c, d, m);
  return s;
}

SurfaceMesh rebuild(const SurfaceMesh& src, size_t skip, bool flip_one) {
  SurfaceMesh s;
  for (int i = 0; i < src.vertex_count(); ++i) s.add_vertex(src.positions()[i], src.vertex_materials()[i]);
  for (size_t i = 0; i < src.triangles().size(); ++i) {
    if (i == skip) continue;
    auto t = src.triangles()[i];
    if (flip_one && i == 0) std::swap(t.v[1], t.v[2]);
    s.add_triangle(t.v[0], t.v[1], t.v[2], t.material);
  }
  return s;
}

TEST(MeshValidate, ClosedTetrahedronIsOk) {
  const MeshReport r = validate(tetra(Vec3::Zero(), kFirstLiquid));
  EXPECT_TRUE(r.ok()) << r.first_defect();
  EXPECT_NEAR(r.materials[0].volume, 1.0 / 6.0, 1e-15);
}

TEST(MeshValidate, MissingTriangleGivesBoundaryEdges) {
  const MeshReport r = validate(rebuild(tetra(Vec3::Zero(), kFirstLiquid), 2, false));
  EXPECT_EQ(r.materials[0].boundary_edges, 3);
  EXPECT_NE(r.first_defect().find("boundary edges"), std::string::npos);
}

TEST(MeshValidate, FlippedTriangleGivesMisorientedEdges) {
  const MeshReport r = validate(rebuild(tetra(Vec3::Zero(), kFirstLiquid), 99, true));
  EXPECT_EQ(r.materials[0].misoriented_edges, 3);
  EXPECT_FALSE(r.ok());
}

TEST(MeshValidate, FinDetectedAsNonManifoldEdge) {
  SurfaceMesh s = tetra(Vec3::Zero(), kFirstLiquid);
  const int e = s.add_vertex(Vec3(0.5, -1, 0), kFirstLiquid);
  s.add_triangle(0, 1, e, kFirstLiquid);  // third triangle on edge (0,1)
  const MeshReport r = validate(s);
  EXPECT_EQ(r.materials[0].nonmanifold_edges, 1);
  EXPECT_FALSE(r.ok());
}

TEST(MeshValidate, TetrahedraSharingOneVertexAreNotVertexManifold) {
  SurfaceMesh s = tetra(Vec3::Zero(), kFirstLiquid);
  // A second tetrahedron that reuses vertex 3 (0,0,1) as its origin.
  const int b = s.add_vertex(Vec3(1, 0, 1), kFirstLiquid), c = s.add_vertex(Vec3(0, 1, 1), kFirstLiquid);
  const int d = s.add_vertex(Vec3(0, 0, 2), kFirstLiquid);
  s.add_triangle(3, c, b, kFirstLiquid);
  s.add_triangle(3, b, d, kFirstLiquid);
  s.add_triangle(3, d, c, kFirstLiquid);
  s.add_triangle(b, c, d, kFirstLiquid);
  const MeshReport r = validate(s);
  EXPECT_EQ(r.materials[0].boundary_edges, 0);
  EXPECT_EQ(r.materials[0].nonmanifold_vertices, 1);
  EXPECT_NE(r.first_defect().find("non-manifold vertices"), std::string::npos);
}

TEST(MeshValidate, InnerShellIsANegativeComponent) {
  SurfaceMesh s = make_icosphere(Vec3::Zero(), 1.0, 0.1, kFirstLiquid);
  const SurfaceMesh inner = make_icosphere(Vec3::Zero(), 0.5, 0.1, kFirstLiquid);
  s.append(inner, true);
  const MeshReport r = validate(s);
  ASSERT_TRUE(r.ok()) << r.first_defect();
  ASSERT_EQ(r.materials[0].component_volumes.size(), 2u);
  EXPECT_GT(r.materials[0].component_volumes[0], 0);
  EXPECT_LT(r.materials[0].component_volumes[1], 0);
  EXPECT_NEAR(r.materials[0].volume,
              r.materials[0].component_volumes[0] + r.materials[0].component_volumes[1], 1e-12);
}

TEST(MeshValidate, MaterialsAreCheckedSeparately) {
  SurfaceMesh s = tetra(Vec3::Zero(), kFirstLiquid);
  s.append(rebuild(tetra(Vec3(3, 0, 0), kFirstLiquid + 1), 0, false));
  const MeshReport r = validate(s);
  ASSERT_EQ(r.materials.size(), 2u);
  EXPECT_TRUE(r.materials[0].closed_manifold());
  EXPECT_EQ(r.materials[1].boundary_edges, 3);
  EXPECT_NE(r.first_defect().find("material 3"), std::string::npos);
}

TEST(MeshValidate, NonFiniteVertexIsADefect) {
  SurfaceMesh s = tetra(Vec3::Zero(), kFirstLiquid);
  s.mutable_positions()[0] = Vec3(std::nan(""), 0, 0);
  EXPECT_NE(validate(s).first_defect().find("non-finite"), std::string::npos);
}

}  // namespace
}  // namespace meniscus::tracker
