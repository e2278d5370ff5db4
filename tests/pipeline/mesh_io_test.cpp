// PLY export re-imported through assimp gives the same counts and volume; mesh-file loading.
#include <gtest/gtest.h>

#include "pipeline/mesh_io.hpp"
#include "pipeline/output_files.hpp"
#include "scene_test_util.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"

namespace meniscus::pipeline {
namespace {

using tracker::kFirstLiquid;

TEST(MeshIo, PlyRoundTripKeepsCountsAndVolume) {
  testing::TempDir dir;
  const auto mesh = tracker::make_icosphere({0.4, 0.5, 0.6}, 0.2, 0.03, kFirstLiquid).material_mesh(kFirstLiquid);
  const auto path = dir.path() / "water_0000.ply";
  write_file_atomic(path, encode_ply(mesh));
  const tracker::SurfaceMesh back = load_mesh_file(path, kFirstLiquid);
  EXPECT_EQ(back.vertex_count(), static_cast<int>(mesh.positions.size()));
  EXPECT_EQ(back.triangle_count(), static_cast<int>(mesh.triangles.size()));
  const double v0 = tracker::enclosed_volume(mesh.positions, mesh.triangles);
  const auto rep = tracker::validate(back);
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  EXPECT_NEAR(rep.materials[0].volume, v0, 1e-6 * v0);  // float storage
}

TEST(MeshIo, ObjWithSplitCornersIsWeldedClosed) {
  testing::TempDir dir;
  // A tetrahedron whose faces do not share vertex records (as exporters with normals write).
  const auto path = dir.write("tet.obj",
                              "v 0 0 0\nv 0 1 0\nv 1 0 0\n"
                              "v 0 0 0\nv 1 0 0\nv 0 0 1\n"
                              "v 0 0 0\nv 0 0 1\nv 0 1 0\n"
                              "v 1 0 0\nv 0 1 0\nv 0 0 1\n"
                              "f 1 2 3\nf 4 5 6\nf 7 8 9\nf 10 11 12\n");
  const tracker::SurfaceMesh m = load_mesh_file(path, kFirstLiquid);
  EXPECT_EQ(m.vertex_count(), 4);
  const auto rep = tracker::validate(m);
  EXPECT_TRUE(rep.ok()) << rep.first_defect();
  EXPECT_NEAR(rep.materials[0].volume, 1.0 / 6.0, 1e-7);
}

TEST(MeshIo, MissingAndBrokenFilesAreInputErrors) {
  testing::TempDir dir;
  try {
    load_mesh_file(dir.path() / "nope.obj", kFirstLiquid);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.obj: mesh file not found"), std::string::npos);
  }
  const auto junk = dir.write("junk.ply", "this is not a ply file\n");
  try {
    load_mesh_file(junk, kFirstLiquid);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.ply: "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace meniscus::pipeline
