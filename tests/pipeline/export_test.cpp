// The exports as their readers see them: PLY normals and velocity, glTF materials read back by
// assimp, VDB grids read back by OpenVDB (names, narrow band, sign against the mesh), the up
// axis, and a run that writes every format with its solids once.
#include <gtest/gtest.h>

#include <assimp/GltfMaterial.h>
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>
#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>

#include <cstring>
#include <map>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pipeline/export_interfaces.hpp"
#include "pipeline/export_mesh.hpp"
#include "pipeline/gltf_writer.hpp"
#include "pipeline/output_files.hpp"
#include "pipeline/ply_writer.hpp"
#include "pipeline/initial_surfaces.hpp"
#include "pipeline/run_scene.hpp"
#include "pipeline/simulation.hpp"
#include "pipeline/vdb_writer.hpp"
#include "scene_test_util.hpp"
#include "tracker/point_triangle.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/triangle_grid.hpp"

namespace meniscus::pipeline {
namespace {

using tracker::kFirstLiquid;

// A rigid rotation about the y axis through (0.5, 0.5, 0.5): u = omega x (x - c).
class Spin final : public tracker::VelocityField {
 public:
  Vec3 at(const Vec3& x, double) const override { return Vec3(0, 2, 0).cross(x - Vec3(0.5, 0.5, 0.5)); }
};

const Vec3 kCentre{0.45, 0.5, 0.55};
constexpr double kRadius = 0.2;

SceneDesc sphere_scene(const nlohmann::json& exports) {
  nlohmann::json j = testing::small_scene();
  j["materials"][0]["ior"] = 1.36;
  j["materials"][0]["attenuation_distance"] = 0.08;
  j["materials"][0]["attenuation_color"] = {0.7, 0.1, 0.1};
  j["output"]["export"] = exports;
  return parse_scene(j.dump(), "small.json", ".");
}

tracker::FrameSurfaces sphere_frame() {
  tracker::FrameSurfaces f;
  f.materials.push_back(tracker::make_icosphere(kCentre, kRadius, 0.02, kFirstLiquid).material_mesh(kFirstLiquid));
  return f;
}

TEST(Export, PlyCarriesNormalsAndVelocityThatAssimpAndTheHeaderAgreeOn) {
  const SceneDesc scene = sphere_scene(nlohmann::json::object());
  const Spin spin;
  const auto meshes = export_liquids(scene, sphere_frame(), &spin, 0.0);
  ASSERT_EQ(meshes.size(), 1u);
  const ExportMesh& m = meshes[0];
  EXPECT_EQ(m.name, "water");
  testing::TempDir dir;
  const auto path = dir.path() / "water_0000.ply";
  const auto bytes = encode_ply(m);
  write_file_atomic(path, bytes);

  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile(path.string(), 0);
  ASSERT_TRUE(s && s->mNumMeshes == 1) << importer.GetErrorString();
  const aiMesh* am = s->mMeshes[0];
  ASSERT_TRUE(am->HasNormals());
  ASSERT_EQ(am->mNumVertices, m.positions.size());
  for (unsigned i = 0; i < am->mNumVertices; ++i) {
    const Vec3 p(am->mVertices[i].x, am->mVertices[i].y, am->mVertices[i].z);
    const Vec3 n(am->mNormals[i].x, am->mNormals[i].y, am->mNormals[i].z);
    // The sphere's outward normal, up to the faceting of 0.02-long edges.
    ASSERT_GT(n.dot((p - kCentre).normalized()), 0.99) << i;
  }
  // assimp drops vx vy vz: read them where the header says they are.
  const std::string text(bytes.begin(), bytes.end());
  ASSERT_NE(text.find("property float vx\nproperty float vy\nproperty float vz\n"), std::string::npos);
  const size_t body = text.find("end_header\n") + 11;
  for (size_t i = 0; i < m.positions.size(); i += 97) {
    float v[9];
    std::memcpy(v, bytes.data() + body + 36 * i, sizeof v);
    const Vec3 expect = spin.at(m.positions[i], 0.0);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(v[6 + k], expect[k], 1e-6);
  }
}

TEST(Export, ZUpTurnsPositionsNormalsAndVelocities) {
  const Spin spin;
  const auto y = export_liquids(sphere_scene(nlohmann::json::object()), sphere_frame(), &spin, 0.0);
  const auto z = export_liquids(sphere_scene({{"up_axis", "z"}}), sphere_frame(), &spin, 0.0);
  ASSERT_EQ(y[0].positions.size(), z[0].positions.size());
  for (size_t i = 0; i < y[0].positions.size(); ++i) {
    EXPECT_EQ(z[0].positions[i], Vec3(y[0].positions[i].x(), -y[0].positions[i].z(), y[0].positions[i].y()));
    EXPECT_NEAR(z[0].normals[i].z(), y[0].normals[i].y(), 1e-12);
    EXPECT_NEAR(z[0].velocities[i].y(), -y[0].velocities[i].z(), 1e-12);
  }
  // Turning keeps the mesh outward-oriented (a rotation, not a mirror).
  EXPECT_NEAR(tracker::enclosed_volume(z[0].positions, z[0].triangles),
              tracker::enclosed_volume(y[0].positions, y[0].triangles), 1e-12);
}

TEST(Export, GlbReadBackByAssimpHasNamedNodesAndTheSceneMaterials) {
  const SceneDesc scene = sphere_scene(nlohmann::json::object());
  const Spin spin;
  tracker::FrameSurfaces f = sphere_frame();
  f.materials.push_back(tracker::make_icosphere({0.7, 0.5, 0.5}, 0.1, 0.03, kFirstLiquid + 1).material_mesh(kFirstLiquid + 1));
  const auto meshes = export_liquids(scene, f, &spin, 0.0);
  testing::TempDir dir;
  const auto path = dir.path() / "frame_0000.glb";
  write_file_atomic(path, encode_glb(scene, meshes));

  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile(path.string(), 0);
  ASSERT_TRUE(s) << importer.GetErrorString();
  ASSERT_EQ(s->mNumMeshes, 2u);
  ASSERT_TRUE(s->mRootNode->FindNode("water") && s->mRootNode->FindNode("oil"));
  EXPECT_EQ(s->mNumCameras, 1u);
  for (unsigned i = 0; i < s->mNumMeshes; ++i) {
    const aiMesh* am = s->mMeshes[i];
    const ExportMesh& m = meshes[i];
    EXPECT_EQ(am->mNumVertices, m.positions.size());
    EXPECT_EQ(am->mNumFaces, m.triangles.size());
    EXPECT_TRUE(am->HasNormals());
    const aiMaterial* mat = s->mMaterials[am->mMaterialIndex];
    aiString name;
    mat->Get(AI_MATKEY_NAME, name);
    EXPECT_EQ(std::string(name.C_Str()), m.name);
    float ior = 0, transmission = 0;
    EXPECT_EQ(mat->Get(AI_MATKEY_REFRACTI, ior), aiReturn_SUCCESS);
    EXPECT_FLOAT_EQ(ior, static_cast<float>(scene.materials[m.material].ior));
    EXPECT_EQ(mat->Get(AI_MATKEY_TRANSMISSION_FACTOR, transmission), aiReturn_SUCCESS);
    EXPECT_FLOAT_EQ(transmission, 1.0f);
  }
  const aiMaterial* water = s->mMaterials[s->mMeshes[0]->mMaterialIndex];
  float distance = 0;
  EXPECT_EQ(water->Get(AI_MATKEY_VOLUME_ATTENUATION_DISTANCE, distance), aiReturn_SUCCESS);
  EXPECT_FLOAT_EQ(distance, 0.08f);
}

TEST(Export, VdbHoldsANarrowBandSdfPerLiquidAndTheVelocity) {
  const SceneDesc scene = sphere_scene(nlohmann::json::object());
  const Spin spin;
  const auto meshes = export_liquids(scene, sphere_frame(), &spin, 0.0);
  const double h = scene.h(), voxel = 0.5 * h;
  testing::TempDir dir;
  const auto path = dir.path() / "frame_0000.vdb";
  write_file_atomic(path, encode_vdb(meshes, {voxel, 3.0, UpAxis::y}, &spin, 0.0));

  openvdb::initialize();
  openvdb::io::File file(path.string());
  file.open();
  auto grids = file.getGrids();
  file.close();
  ASSERT_EQ(grids->size(), 2u);
  auto sdf = openvdb::gridPtrCast<openvdb::FloatGrid>(grids->at(0));
  auto vel = openvdb::gridPtrCast<openvdb::Vec3SGrid>(grids->at(1));
  ASSERT_TRUE(sdf && vel);
  EXPECT_EQ(sdf->getName(), "water");
  EXPECT_EQ(sdf->getGridClass(), openvdb::GRID_LEVEL_SET);
  EXPECT_EQ(vel->getName(), "velocity");
  EXPECT_NEAR(sdf->background(), 3.0 * voxel, 1e-6);  // the band's half width
  EXPECT_NEAR(sdf->voxelSize()[0], voxel, 1e-12);

  // Sign and distance at points along rays from the centre, against the sphere.
  openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> sample(*sdf);
  int checked = 0;
  for (int k = 0; k < 50; ++k) {
    const Vec3 dir_k = Vec3(std::sin(0.7 * k) * std::cos(1.3 * k), std::cos(0.7 * k), std::sin(0.7 * k) * std::sin(1.3 * k)).normalized();
    for (double r : {0.0, 0.5 * kRadius, kRadius - 2 * voxel, kRadius - voxel, kRadius + voxel, kRadius + 2 * voxel, 2 * kRadius}) {
      const Vec3 p = kCentre + r * dir_k;
      const double d = sample.wsSample(openvdb::Vec3R(p.x(), p.y(), p.z()));
      const double exact = r - kRadius;
      if (std::abs(exact) < 2.5 * voxel) {  // in the band
        EXPECT_NEAR(d, exact, 0.25 * voxel) << r;
      }
      EXPECT_EQ(d < 0, exact < 0) << "r " << r;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 350);
  // The velocity covers the band and is the field's there.
  EXPECT_EQ(vel->activeVoxelCount(), sdf->activeVoxelCount());
  for (auto it = vel->cbeginValueOn(); it; ++it) {
    const openvdb::Vec3d w = vel->indexToWorld(it.getCoord());
    const Vec3 expect = spin.at(Vec3(w.x(), w.y(), w.z()), 0.0);
    ASSERT_NEAR((*it)[0], expect.x(), 1e-5);
    ASSERT_NEAR((*it)[2], expect.z(), 1e-5);
  }
}

TEST(Export, ARunWritesEveryFormatAndItsSolidsOnce) {
  nlohmann::json j = testing::small_scene();
  j["materials"].push_back({{"name", "glass"}, {"kind", "solid"}});
  j["bodies"].push_back({{"shape", "box"}, {"min", {0.0, 0.0, 0.0}}, {"max", {1.0, 0.1, 1.0}}, {"material", "glass"}});
  j["output"] = {{"preview", false}, {"export", {{"glb", true}, {"vdb", true}, {"up_axis", "z"}}}};
  const SceneDesc scene = parse_scene(j.dump(), "small.json", ".");
  testing::TempDir dir;
  RunOptions opt;
  opt.output_dir = dir.path();
  opt.quiet = true;
  EXPECT_EQ(run_scene(scene, opt).frames_written, 3);
  const auto mesh = dir.path() / "mesh";
  for (const char* f : {"glass.ply", "glass.glb", "glass.vdb", "scene.json"}) EXPECT_TRUE(std::filesystem::exists(mesh / f)) << f;
  for (int k = 0; k < 3; ++k) {
    for (const std::string f : {"water_", "oil_"}) EXPECT_TRUE(std::filesystem::exists(mesh / frame_file_name(f, k, ".ply")));
    EXPECT_TRUE(std::filesystem::exists(mesh / frame_file_name("frame_", k, ".glb")));
    EXPECT_TRUE(std::filesystem::exists(mesh / frame_file_name("frame_", k, ".vdb")));
  }
  std::ifstream in(mesh / "scene.json");
  const auto manifest = nlohmann::json::parse(in);
  EXPECT_EQ(manifest["up_axis"], "z");
  int solids = 0;
  for (const auto& m : manifest["materials"]) solids += m["kind"] == "solid" && m["name"] == "glass";
  EXPECT_EQ(solids, 1);
  EXPECT_EQ(manifest["files"]["vdb"], true);
}


// A closed box [lo, hi] with `n` quads per unit length along each axis, every quad split along
// the same world diagonal, so that two boxes sharing a face share its triangles exactly.
ExportMesh lattice_box(const Vec3& lo, const Vec3& hi, int n, int material, const std::string& name) {
  ExportMesh m;
  m.name = name, m.material = material;
  std::array<int, 3> cells;
  for (int a = 0; a < 3; ++a) cells[a] = static_cast<int>(std::lround((hi[a] - lo[a]) * n));
  std::map<std::array<int, 3>, int> index;
  auto vertex = [&](std::array<int, 3> c) {
    const auto [it, fresh] = index.try_emplace(c, static_cast<int>(m.positions.size()));
    // On the global lattice of 1/n, so that two boxes' shared points are bitwise equal.
    if (fresh) {
      Vec3 p;
      for (int a = 0; a < 3; ++a) p[a] = static_cast<double>(std::lround(lo[a] * n) + c[a]) / n;
      m.positions.push_back(p);
    }
    return it->second;
  };
  for (int w = 0; w < 3; ++w) {
    const int u = (w + 1) % 3, v = (w + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < cells[u]; ++i) {
        for (int j = 0; j < cells[v]; ++j) {
          auto corner = [&](int di, int dj) {
            std::array<int, 3> c;
            c[w] = side * cells[w], c[u] = i + di, c[v] = j + dj;
            return vertex(c);
          };
          const int a = corner(0, 0), b = corner(1, 0), c = corner(1, 1), d = corner(0, 1);
          // (u, v, w) is right-handed: a b c turns about +w; the low side turns the other way.
          if (side == 1) m.triangles.push_back({a, b, c}), m.triangles.push_back({a, c, d});
          else m.triangles.push_back({a, c, b}), m.triangles.push_back({a, d, c});
        }
      }
    }
  }
  return m;
}

std::vector<ExportMesh> two_boxes() {
  return {lattice_box({0.2, 0.2, 0.2}, {0.5, 0.7, 0.6}, 20, 1, "water"),
          lattice_box({0.5, 0.3, 0.2}, {0.8, 0.6, 0.6}, 20, 2, "oil")};
}

// Distance from p to the nearest triangle of `m` among those `pick` selects.
double distance_to(const ExportMesh& m, const Vec3& p, const std::vector<int>& neighbours, int pick) {
  double best = INFINITY;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    if (neighbours[t] != pick) continue;
    const auto& tri = m.triangles[t];
    best = std::min(best, tracker::point_triangle_distance(p, m.positions[tri[0]], m.positions[tri[1]], m.positions[tri[2]]));
  }
  return best;
}

// Crossing triangle pairs anywhere in m.
long self_intersections(const ExportMesh& m) {
  return count_crossings(m, std::vector<bool>(m.positions.size(), true), 0.05);
}

TEST(ExportInterfaces, ContactsAreFoundOncePerPairOfCopies) {
  const auto boxes = two_boxes();
  const auto nb = contact_neighbours(boxes);
  // The shared face x = 0.5, y in [0.3, 0.6], z in [0.2, 0.6]: 6 x 8 quads of 1/20.
  EXPECT_EQ(std::count(nb[0].begin(), nb[0].end(), 1), 96);
  EXPECT_EQ(std::count(nb[1].begin(), nb[1].end(), 0), 96);
}

TEST(ExportInterfaces, OverlapAndGapPutTheCopiesTheRequestedDistanceApart) {
  const double h = 1.0 / 64, d = 0.03 * h;
  for (const double signed_d : {d, -d}) {
    auto boxes = two_boxes();
    const auto before = boxes;
    const auto nb = contact_neighbours(boxes);
    const OffsetStats st = offset_contacts(boxes, signed_d);
    EXPECT_GT(st.contact_vertices, 2 * 7 * 9 - 1);
    EXPECT_EQ(st.limited_vertices, 0);
    double worst = 0;
    for (int i = 0; i < 2; ++i) {
      const ExportMesh& m = boxes[i];
      for (size_t t = 0; t < m.triangles.size(); ++t) {
        if (nb[i][t] < 0) continue;
        for (int v : m.triangles[t]) {
          // Each copy moved half the distance along its own outward normal (+x for water).
          const double moved = (m.positions[v] - before[i].positions[v]).x() * (i == 0 ? 1 : -1);
          EXPECT_NEAR(moved, 0.5 * signed_d, 1e-12);
          worst = std::max(worst, std::abs(distance_to(boxes[1 - i], m.positions[v], nb[1 - i], i) - d));
        }
      }
      EXPECT_EQ(self_intersections(m), 0) << m.name;
    }
    EXPECT_LT(worst, 0.1 * h);
    // Overlap pushes water's copy into the oil: beyond the oil's copy along +x.
    EXPECT_EQ(boxes[0].positions[0].x() < 0.5 + 1e-9, true);
  }
}

TEST(ExportInterfaces, InterfacesWriteEverySurfaceBetweenTwoMediaOnce) {
  const auto boxes = two_boxes();
  const auto parts = interface_meshes(boxes, "air");
  ASSERT_EQ(parts.size(), 3u);
  std::map<std::string, const InterfaceMesh*> by_name;
  for (const auto& p : parts) by_name[p.mesh.name] = &p;
  ASSERT_TRUE(by_name.count("water__oil") && by_name.count("water__air") && by_name.count("oil__air"));
  EXPECT_EQ(by_name["water__oil"]->mesh.triangles.size(), 96u);
  EXPECT_EQ(by_name["water__oil"]->inside, 1);
  EXPECT_EQ(by_name["water__oil"]->outside, 2);
  EXPECT_EQ(by_name["oil__air"]->outside, -1);
  EXPECT_EQ(by_name["water__air"]->mesh.triangles.size() + 96, boxes[0].triangles.size());
  EXPECT_EQ(by_name["oil__air"]->mesh.triangles.size() + 96, boxes[1].triangles.size());
  // Oriented out of water into oil: +x.
  const ExportMesh& c = by_name["water__oil"]->mesh;
  for (const auto& t : c.triangles) {
    ASSERT_GT((c.positions[t[1]] - c.positions[t[0]]).cross(c.positions[t[2]] - c.positions[t[0]]).x(), 0);
  }
  // The three open pieces close up again: every edge is used twice over all of them, but for the
  // contact's rim (2 x (6 + 8) edges), where three surfaces meet.
  std::map<std::pair<long, long>, int> uses;
  auto key = [](const Vec3& p) { return std::lround(p.x() * 1e6) * 1000003L * 1000003L + std::lround(p.y() * 1e6) * 1000003L + std::lround(p.z() * 1e6); };
  for (const auto& p : parts) {
    for (const auto& t : p.mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        long a = key(p.mesh.positions[t[k]]), b = key(p.mesh.positions[t[(k + 1) % 3]]);
        ++uses[{std::min(a, b), std::max(a, b)}];
      }
    }
  }
  int triple = 0, other = 0;
  for (const auto& [e, n] : uses) n == 3 ? ++triple : n == 2 ? 0 : ++other;
  EXPECT_EQ(triple, 28);
  EXPECT_EQ(other, 0);
}


TEST(ExportInterfaces, OverlapReachesIntoTheWallAndGapStopsShortOfIt) {
  const double h = 1.0 / 64, d = 0.03 * h, reach = 0.5 * h;
  // A wall slab 0.002 (0.13 h) beyond the water's face x = 0.5.
  ExportMesh wall = lattice_box({0.5, 0.1, 0.1}, {0.9, 0.8, 0.7}, 20, 3, "cup");
  for (auto& p : wall.positions) p.x() += 0.002;
  const std::vector<ExportMesh> solids{wall};
  for (const double signed_d : {d, -d}) {
    std::vector<ExportMesh> water{lattice_box({0.2, 0.2, 0.2}, {0.5, 0.7, 0.6}, 20, 1, "water")};
    const auto before = water;
    const OffsetStats st = offset_against_solids(water, solids, signed_d, reach);
    EXPECT_EQ(st.contact_vertices, 11 * 9);  // the face x = 0.5: 11 x 9 lattice points
    EXPECT_EQ(st.limited_vertices, 0);
    for (size_t v = 0; v < water[0].positions.size(); ++v) {
      const Vec3& p0 = before[0].positions[v];
      const Vec3& p = water[0].positions[v];
      if (p0.x() == 0.5) {
        EXPECT_NEAR(p.x(), 0.502 + signed_d, 1e-12);  // into the wall by d, or d short of it
      } else {
        EXPECT_EQ(p, p0);
      }
    }
    EXPECT_EQ(self_intersections(water[0]), 0);
  }
}

TEST(ExportInterfaces, AMoveThatMakesAMeshCrossItselfIsPutBack) {
  const std::vector<ExportMesh> before{lattice_box({0.2, 0.2, 0.2}, {0.4, 0.4, 0.4}, 20, 1, "water")};
  std::vector<ExportMesh> moved = before;
  // A vertex of the face x = 0.2 pushed through the face x = 0.4; one of the face y = 0.4 moved
  // harmlessly.
  int through = -1, harmless = -1;
  for (size_t v = 0; v < before[0].positions.size(); ++v) {
    const Vec3& p = before[0].positions[v];
    if (p.x() == 0.2 && std::abs(p.y() - 0.3) < 1e-9 && std::abs(p.z() - 0.3) < 1e-9) through = static_cast<int>(v);
    if (p.y() == 0.4 && std::abs(p.x() - 0.3) < 1e-9 && std::abs(p.z() - 0.3) < 1e-9) harmless = static_cast<int>(v);
  }
  ASSERT_GE(through, 0);
  ASSERT_GE(harmless, 0);
  moved[0].positions[through] = Vec3(0.45, 0.311, 0.307);  // off the lattice: no edge-on hits
  moved[0].positions[harmless].y() = 0.401;
  std::vector<bool> mask(before[0].positions.size(), false);
  mask[through] = mask[harmless] = true;
  EXPECT_GT(count_crossings(moved[0], mask, 0.05), 0);
  EXPECT_EQ(undo_crossings(moved, before, 0.05), 1);
  EXPECT_EQ(moved[0].positions[through], before[0].positions[through]);
  EXPECT_EQ(moved[0].positions[harmless].y(), 0.401);
  EXPECT_EQ(count_crossings(moved[0], mask, 0.05), 0);
}

TEST(ExportInterfaces, RlsContactsMoveAlongTheirLatticeEdges) {
  nlohmann::json j = testing::small_scene();
  j["resolution"] = 64;  // the drop 5 h inside the water's surface: it stays a region
  j["bodies"][1] = {{"shape", "sphere"}, {"center", {0.3, 0.5, 0.5}}, {"radius", 0.07}, {"material", "oil"},
                    {"representation", "rls"}};  // an RLS drop inside mesh water: contoured into S+
  const SceneDesc scene = parse_scene(j.dump(), "small.json", ".");
  Simulation sim(scene, build_initial_surfaces(scene));
  sim.step();  // the region learns its neighbour (water) in the first pass: then it is a cavity
  auto meshes = export_liquids(scene, sim.frame().surfaces, nullptr, 0.0);
  ASSERT_EQ(meshes.size(), 2u);
  const auto before = meshes;
  const auto nb = contact_neighbours(meshes);
  const double h = scene.h(), d = 0.03 * h;
  const OffsetStats st = offset_contacts(meshes, d);
  int rls_moved = 0, on_edge = 0, on_axis = 0, close = 0, measured = 0;
  for (int i = 0; i < 2; ++i) {
    const ExportMesh& m = meshes[i];
    ASSERT_GE(m.rls_first_vertex, 0) << m.name;  // oil's region, water's cavity
    std::vector<std::array<int, 3>> other;
    for (size_t t = 0; t < meshes[1 - i].triangles.size(); ++t) {
      if (nb[1 - i][t] == i) other.push_back(meshes[1 - i].triangles[t]);
    }
    const tracker::TriangleGrid grid(meshes[1 - i].positions, other, 2 * h);
    for (size_t v = m.rls_first_vertex; v < m.positions.size(); ++v) {
      const Vec3 step = m.positions[v] - before[i].positions[v];
      if (step.squaredNorm() == 0) continue;
      ++rls_moved;
      // On a lattice edge: one coordinate off the lattice planes (loop centres have three).
      int off = 0;
      for (int a = 0; a < 3; ++a) {
        const double u = (before[i].positions[v][a] - m.rls_origin[a]) / m.rls_h;
        off += std::abs(u - std::round(u)) > 1e-6;
      }
      on_edge += off == 1;
      on_axis += off == 1 && (step.array() != 0).count() == 1;
      ++measured;
      close += std::abs(grid.distance(m.positions[v], 4 * h) - d) < 0.1 * h;
    }
  }
  EXPECT_GT(rls_moved, 100);
  // Edge vertices whose surface runs nearly along the edge (|n . edge| <= 0.3) move along n.
  EXPECT_GT(on_edge, 0.6 * rls_moved);
  EXPECT_GT(on_axis, 0.85 * on_edge);
  EXPECT_GT(close, 0.9 * measured) << st.limited_vertices << " limited";
}

TEST(ExportInterfaces, ALiquidAgainstAWallGetsItsOwnInterface) {
  ExportMesh wall = lattice_box({0.5, 0.1, 0.1}, {0.9, 0.8, 0.7}, 20, 3, "cup");
  for (auto& p : wall.positions) p.x() += 0.002;
  const std::vector<ExportMesh> water{lattice_box({0.2, 0.2, 0.2}, {0.5, 0.7, 0.6}, 20, 1, "water")};
  const auto parts = interface_meshes(water, "air", {wall}, 0.5 / 64);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].mesh.name, "water__air");
  EXPECT_EQ(parts[1].mesh.name, "water__cup");
  EXPECT_EQ(parts[1].outside, 3);
  EXPECT_EQ(parts[1].mesh.triangles.size(), 2u * 10 * 8);
  EXPECT_EQ(parts[0].mesh.triangles.size() + parts[1].mesh.triangles.size(), water[0].triangles.size());
}

TEST(ExportInterfaces, ARunInInterfacesModeWritesEachPairWithBothIors) {
  nlohmann::json j = testing::small_scene();
  j["bodies"][1]["center"] = {0.3, 0.5, 0.5};  // the oil inside the water: all of it a contact
  j["bodies"][1]["radius"] = 0.08;
  j["output"] = {{"preview", false}, {"export", {{"interface", "interfaces"}, {"glb", true}}}};
  const SceneDesc scene = parse_scene(j.dump(), "small.json", ".");
  testing::TempDir dir;
  RunOptions opt;
  opt.output_dir = dir.path();
  opt.quiet = true;
  opt.last_frame = 0;
  EXPECT_EQ(run_scene(scene, opt).frames_written, 1);
  const auto f = dir.path() / "mesh" / "interfaces" / "water__air_0000.ply";
  ASSERT_TRUE(std::filesystem::exists(f));
  std::ifstream in(f, std::ios::binary);
  const std::string head((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(head.find("comment inside water 1.33"), std::string::npos);
  EXPECT_NE(head.find("comment outside air 1.0"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "mesh" / "interfaces" / "water__oil_0000.ply"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "mesh" / "interfaces" / "oil__air_0000.ply"));
}

TEST(Export, ExportKeysAreValidated) {
  nlohmann::json j = testing::small_scene();
  j["output"]["export"] = {{"up_axis", "x"}, {"vdb_voxel", -1}, {"glbb", true}, {"interface", "overlapp"}, {"offset", 0}};
  const std::string e = testing::parse_errors(j.dump());
  EXPECT_NE(e.find("/output/export/up_axis"), std::string::npos) << e;
  EXPECT_NE(e.find("/output/export/vdb_voxel"), std::string::npos) << e;
  EXPECT_NE(e.find("/output/export/glbb"), std::string::npos) << e;
  EXPECT_NE(e.find("/output/export/interface"), std::string::npos) << e;
  EXPECT_NE(e.find("/output/export/offset"), std::string::npos) << e;
}

}  // namespace
}  // namespace meniscus::pipeline
