// Bodies become closed per-material meshes; later bodies carve earlier ones exactly when
// nested; partial overlaps are reported; mesh files are loaded, checked and placed.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "pipeline/body_shapes.hpp"
#include "pipeline/initial_surfaces.hpp"
#include "scene_test_util.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/rls_contour.hpp"

namespace meniscus::pipeline {
namespace {

using nlohmann::json;

SceneDesc scene_with(const json& bodies, const std::filesystem::path& base = ".") {
  json j = testing::small_scene();
  j["resolution"] = 48;
  j["materials"].push_back({{"name", "air"}, {"kind", "air"}});
  j["materials"].push_back({{"name", "glass"}, {"kind", "solid"}});
  j["bodies"] = bodies;
  return parse_scene(j.dump(), "scene.json", base);
}

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

TEST(InitialSurfaces, SeparateBodiesStayAsTheyAre) {
  const InitialSurfaces s =
      build_initial_surfaces(parse_scene(testing::small_scene().dump(), "scene.json", "."));
  const auto rep = tracker::validate(s.liquids);
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  ASSERT_EQ(rep.materials.size(), 2u);
  EXPECT_NEAR(rep.materials[0].volume, sphere_volume(0.15), 0.01 * sphere_volume(0.15));
  EXPECT_NEAR(rep.materials[1].volume, sphere_volume(0.12), 0.01 * sphere_volume(0.12));
  EXPECT_TRUE(s.warnings.empty());
}

TEST(InitialSurfaces, NestedBodyCarvesAnInnerShell) {
  // An oil drop inside a water layer: water gains the drop's surface, reversed.
  const SceneDesc scene = scene_with(json::parse(R"([
    {"shape": "layer", "height": 0.6, "material": "water"},
    {"shape": "sphere", "center": [0.5, 0.3, 0.5], "radius": 0.15, "material": "oil"}])"));
  const InitialSurfaces s = build_initial_surfaces(scene);
  const auto rep = tracker::validate(s.liquids);
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  const auto* water = rep.find(tracker::kFirstLiquid);
  const auto* oil = rep.find(tracker::kFirstLiquid + 1);
  ASSERT_TRUE(water && oil);
  ASSERT_EQ(water->component_volumes.size(), 2u);
  EXPECT_NEAR(water->component_volumes[0], 0.6, 1e-12);
  EXPECT_NEAR(water->component_volumes[1], -oil->volume, 1e-12);  // the same surface, reversed
  EXPECT_NEAR(water->volume + oil->volume, 0.6, 1e-12);          // no gap, no overlap
  EXPECT_TRUE(s.warnings.empty());
}

TEST(InitialSurfaces, AirBubbleCarvesWithoutAMeshOfItsOwn) {
  const SceneDesc scene = scene_with(json::parse(R"([
    {"shape": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.3, "material": "water"},
    {"shape": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.1, "material": "air"}])"));
  const auto rep = tracker::validate(build_initial_surfaces(scene).liquids);
  ASSERT_EQ(rep.materials.size(), 1u);
  EXPECT_NEAR(rep.materials[0].volume, sphere_volume(0.3) - sphere_volume(0.1), 0.01 * sphere_volume(0.3));
  EXPECT_EQ(rep.materials[0].component_volumes.size(), 2u);
}

TEST(InitialSurfaces, ThreeLevelsOfNesting) {
  const SceneDesc scene = scene_with(json::parse(R"([
    {"shape": "box", "min": [0.1, 0.1, 0.1], "max": [0.9, 0.9, 0.9], "material": "water"},
    {"shape": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.3, "material": "oil"},
    {"shape": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.1, "material": "water"}])"));
  const auto rep = tracker::validate(build_initial_surfaces(scene).liquids);
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  const auto* water = rep.find(tracker::kFirstLiquid);
  const auto* oil = rep.find(tracker::kFirstLiquid + 1);
  EXPECT_EQ(water->component_volumes.size(), 3u);  // box, reversed oil sphere, inner drop
  EXPECT_EQ(oil->component_volumes.size(), 2u);    // sphere, reversed inner drop
  EXPECT_NEAR(water->volume + oil->volume, 0.8 * 0.8 * 0.8, 1e-12);
}

TEST(InitialSurfaces, SameMaterialInsideIsRedundantAndContainedBodiesVanish) {
  const SceneDesc scene = scene_with(json::parse(R"([
    {"shape": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.05, "material": "oil"},
    {"shape": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.3, "material": "water"},
    {"shape": "sphere", "center": [0.5, 0.55, 0.5], "radius": 0.1, "material": "water"}])"));
  const auto rep = tracker::validate(build_initial_surfaces(scene).liquids);
  ASSERT_EQ(rep.materials.size(), 1u);  // the oil drop was swallowed by the later water
  EXPECT_EQ(rep.materials[0].component_volumes.size(), 1u);
}

TEST(InitialSurfaces, PartialOverlapIsReported) {
  const SceneDesc scene = scene_with(json::parse(R"([
    {"shape": "sphere", "center": [0.4, 0.5, 0.5], "radius": 0.2, "material": "water"},
    {"shape": "sphere", "center": [0.6, 0.5, 0.5], "radius": 0.2, "material": "oil"}])"));
  const InitialSurfaces s = build_initial_surfaces(scene);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].rfind("/bodies/1 overlaps /bodies/0 partly", 0), 0u) << s.warnings[0];
}

TEST(InitialSurfaces, RlsBodiesBecomeRegionsAndDoNotCarveMeshes) {
  const SceneDesc scene = scene_with(json::parse(R"([
    {"shape": "box", "min": [0.1, 0.1, 0.1], "max": [0.9, 0.9, 0.9], "material": "water"},
    {"shape": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.2, "material": "oil", "representation": "rls"}])"));
  const InitialSurfaces s = build_initial_surfaces(scene);
  ASSERT_TRUE(s.rls.has_value());
  ASSERT_EQ(s.rls->region_count(), 2);
  EXPECT_EQ(s.rls->region(1).material, tracker::kFirstLiquid + 1);
  EXPECT_EQ(s.rls->sample(Vec3(0.5, 0.5, 0.5)).code, 1);
  const auto rep = tracker::validate(s.liquids);
  ASSERT_EQ(rep.materials.size(), 1u);  // only the water box is a mesh, with no pocket
  EXPECT_EQ(rep.materials[0].component_volumes.size(), 1u);
}

TEST(InitialSurfaces, SlottedSphereMeshIsContouredClosed) {
  const SceneDesc scene = scene_with(json::parse(R"([
    {"shape": "slotted_sphere", "center": [0.5, 0.5, 0.5], "radius": 0.3, "slot_width": 0.1,
     "slot_depth": 0.25, "material": "water"}])"));
  const auto rep = tracker::validate(build_initial_surfaces(scene).liquids);
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  // Sphere minus the slot's part inside it: about 4/3 pi r^3 - 0.1 * 0.25 * 2 * 0.27.
  const double expected = sphere_volume(0.3) - 0.1 * 0.25 * 2 * 0.27;
  EXPECT_NEAR(rep.materials[0].volume, expected, 0.03 * expected);
}

// A layered drink set to turn over: two cylinders share a waved contact, which both copies
// carry the same (vertices at the same places), and the wave moves liquid from one to the other.
TEST(InitialSurfaces, PerturbedCylindersShareTheirWavedContact) {
  const SceneDesc scene = scene_with(json::parse(R"([
    {"shape": "cylinder", "center": [0.5, 0.2, 0.5], "radius": 0.2, "height": 0.2, "material": "water",
     "perturb": {"height": 0.4, "amplitude": 0.02, "wavelength": 0.5}},
    {"shape": "cylinder", "center": [0.5, 0.4, 0.5], "radius": 0.2, "height": 0.2, "material": "oil",
     "perturb": {"height": 0.4, "amplitude": 0.02, "wavelength": 0.5}}])"));
  const InitialSurfaces s = build_initial_surfaces(scene);
  const auto rep = tracker::validate(s.liquids);
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  ASSERT_EQ(rep.materials.size(), 2u);
  // The same pair without the wave: the wave only moves liquid across the contact.
  const SceneDesc flat = scene_with(json::parse(R"([
    {"shape": "cylinder", "center": [0.5, 0.2, 0.5], "radius": 0.2, "height": 0.2, "material": "water"},
    {"shape": "cylinder", "center": [0.5, 0.4, 0.5], "radius": 0.2, "height": 0.2, "material": "oil"}])"));
  const auto flat_rep = tracker::validate(build_initial_surfaces(flat).liquids);
  ASSERT_EQ(flat_rep.materials.size(), 2u);
  const double cylinder = flat_rep.materials[0].volume;
  EXPECT_NEAR(cylinder, std::numbers::pi * 0.2 * 0.2 * 0.2, 0.01 * cylinder);
  EXPECT_NEAR(rep.materials[0].volume + rep.materials[1].volume, 2 * cylinder, 1e-4 * cylinder);
  EXPECT_GT(std::abs(rep.materials[0].volume - cylinder), 1e-3 * cylinder) << "the wave moved nothing";
  std::map<std::array<double, 3>, std::set<tracker::MaterialId>> at;
  double lo = 1, hi = 0;
  for (int v = 0; v < s.liquids.vertex_count(); ++v) {
    const Vec3& p = s.liquids.positions()[v];
    if (std::abs(p.y() - 0.4) > 0.03 || std::hypot(p.x() - 0.5, p.z() - 0.5) > 0.19) continue;
    at[{p.x(), p.y(), p.z()}].insert(s.liquids.vertex_materials()[v]);
    lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
  }
  EXPECT_GT(hi - lo, 0.03) << "the cap is not waved";
  ASSERT_GT(at.size(), 20u) << "no rings inside the cap";
  for (const auto& [p, materials] : at) EXPECT_EQ(materials.size(), 2u) << "a contact vertex without its copy";
}

TEST(InitialSurfaces, SolidsStandApart) {
  const SceneDesc scene = scene_with(json::parse(R"([
    {"shape": "box", "min": [0, 0, 0], "max": [1, 0.05, 1], "material": "glass"},
    {"shape": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.2, "material": "water"}])"));
  const InitialSurfaces s = build_initial_surfaces(scene);
  ASSERT_EQ(s.solids.size(), 1u);
  EXPECT_EQ(scene.materials[s.solids[0].material].name, "glass");
  EXPECT_EQ(tracker::validate(s.liquids).materials.size(), 1u);
}

TEST(InitialSurfaces, MeshFileBodiesAreLoadedPlacedAndChecked) {
  testing::TempDir dir;
  // Unit tetrahedron, written inward-facing: the loader turns it outward.
  dir.write("tet.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\n");
  dir.write("open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const SceneDesc ok = scene_with(json::parse(R"([
    {"shape": "mesh", "file": "tet.obj", "scale": 0.5, "translate": [0.2, 0.2, 0.2], "material": "water"}])"),
                                  dir.path());
  const auto rep = tracker::validate(build_initial_surfaces(ok).liquids);
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  EXPECT_NEAR(rep.materials[0].volume, 0.125 / 6.0, 1e-7);

  // The same file as an RLS region: inside by voxelization, distance to the mesh.
  const SceneDesc as_rls = scene_with(json::parse(R"([
    {"shape": "mesh", "file": "tet.obj", "scale": 0.5, "translate": [0.2, 0.2, 0.2], "material": "water",
     "representation": "rls"}])"), dir.path());
  const InitialSurfaces r = build_initial_surfaces(as_rls);
  ASSERT_TRUE(r.rls.has_value());
  EXPECT_EQ(r.rls->sample(Vec3(0.25, 0.25, 0.25)).code, 1);
  EXPECT_EQ(r.rls->sample(Vec3(0.6, 0.6, 0.6)).code, 0);
  EXPECT_EQ(r.liquids.triangle_count(), 0);

  const SceneDesc bad = scene_with(json::parse(R"([
    {"shape": "mesh", "file": "open.obj", "material": "water"},
    {"shape": "mesh", "file": "missing.obj", "material": "oil"},
    {"shape": "mesh", "file": "tet.obj", "scale": 3, "material": "oil"}])"),
                                   dir.path());
  try {
    build_initial_surfaces(bad);
    FAIL();
  } catch (const InputError& e) {
    ASSERT_EQ(e.messages().size(), 3u) << e.what();
    EXPECT_NE(e.messages()[0].find("/bodies/0/file: "), std::string::npos);
    EXPECT_NE(e.messages()[0].find("expected a closed manifold mesh, found"), std::string::npos);
    EXPECT_NE(e.messages()[1].find("/bodies/1/file: "), std::string::npos);
    EXPECT_NE(e.messages()[1].find("missing.obj: mesh file not found"), std::string::npos);
    EXPECT_NE(e.messages()[2].find("/bodies/2: the transformed mesh extends outside the domain"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace meniscus::pipeline

namespace meniscus::pipeline {
namespace {

// The two connected spherical bulbs of the paper's Fig. 15: the rendered mesh is a closed
// shell whose volume matches the signed distance the fluid solver uses for its walls.
TEST(InitialSurfaces, DoubleBulbMeshAgreesWithItsSignedDistance) {
  const SceneDesc scene = scene_with(json::parse(R"([
    {"shape": "double_bulb", "center": [0.5, 0.5, 0.5], "radius": 0.18, "height": 0.36, "neck": 0.06, "wall": 0.05,
     "material": "glass", "edge_length": 0.008}])"));
  const InitialSurfaces s = build_initial_surfaces(scene);
  ASSERT_EQ(s.solids.size(), 1u);
  tracker::SurfaceMesh shell;
  shell.append(s.solids[0].mesh);
  const auto rep = tracker::validate(shell);
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  // Volume of {sdf < 0} by midpoint quadrature on a fine lattice.
  const auto sdf = body_sdf(scene.bodies[0], scene.domain);
  const int n = 200;
  double inside = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) inside += sdf(Vec3((i + 0.5) / n, (j + 0.5) / n, (k + 0.5) / n)) < 0;
  const double v_sdf = inside / (double(n) * n * n);
  EXPECT_NEAR(rep.materials[0].volume, v_sdf, 0.03 * v_sdf);
  // A point in each cavity and in the neck is open; a point in the wall is solid.
  EXPECT_GT(sdf(Vec3(0.5, 0.32, 0.5)), 0);
  EXPECT_GT(sdf(Vec3(0.5, 0.5, 0.5)), 0);
  EXPECT_GT(sdf(Vec3(0.5, 0.68, 0.5)), 0);
  EXPECT_LT(sdf(Vec3(0.5 + 0.2, 0.32, 0.5)), 0);
}

TEST(InitialSurfaces, DoubleBulbIsAContainer) {
  json j = testing::small_scene();
  j["bodies"] = json::parse(R"([
    {"shape": "double_bulb", "center": [0.5, 0.5, 0.5], "radius": 0.18, "height": 0.36, "neck": 0.06, "wall": 0.05,
     "material": "water"}])");
  EXPECT_NE(testing::parse_errors(j.dump()).find("/bodies/0/shape: a double_bulb is a container; expected a solid material"),
            std::string::npos);
}

TEST(InitialSurfaces, HemisphereIsTheUpperHalfOfItsSphere) {
  const SceneDesc scene = scene_with(json::parse(R"([
    {"shape": "hemisphere", "center": [0.5, 0.2, 0.5], "radius": 0.25, "material": "water"}])"));
  const InitialSurfaces s = build_initial_surfaces(scene);
  const auto rep = tracker::validate(s.liquids);
  ASSERT_TRUE(rep.ok()) << rep.first_defect();
  EXPECT_NEAR(rep.materials[0].volume, 0.5 * sphere_volume(0.25), 0.01 * sphere_volume(0.25));
  EXPECT_NEAR(s.liquids.bounds().min.y(), 0.2, 1e-9);
  const auto sdf = body_sdf(scene.bodies[0], scene.domain);
  EXPECT_LT(sdf(Vec3(0.5, 0.3, 0.5)), 0.0);
  EXPECT_GT(sdf(Vec3(0.5, 0.1, 0.5)), 0.0);
}

// "tracker": {"representation": "rls"}: every liquid and air body becomes a region, a layer
// included (closed at the walls), later bodies carving earlier ones; solids stay meshes.
TEST(InitialSurfaces, PureRlsRepresentationMakesEveryLiquidARegion) {
  json j = testing::small_scene();
  j["resolution"] = 40;
  j["materials"].push_back({{"name", "air"}, {"kind", "air"}});
  j["materials"].push_back({{"name", "glass"}, {"kind", "solid"}});
  j["bodies"] = json::parse(R"([
    {"shape": "layer", "height": 0.4, "material": "water"},
    {"shape": "sphere", "center": [0.5, 0.2, 0.5], "radius": 0.1, "material": "oil"},
    {"shape": "sphere", "center": [0.5, 0.2, 0.5], "radius": 0.05, "material": "air"},
    {"shape": "box", "min": [0.0, 0.8, 0.0], "max": [0.1, 0.9, 0.1], "material": "glass"}])");
  j["tracker"] = {{"representation", "rls"}};
  const InitialSurfaces s = build_initial_surfaces(parse_scene(j.dump(), "scene.json", "."));
  EXPECT_EQ(s.liquids.triangle_count(), 0);
  EXPECT_EQ(s.solids.size(), 1u);
  ASSERT_TRUE(s.rls.has_value());
  ASSERT_EQ(s.rls->region_count(), 4);
  EXPECT_EQ(s.rls->sample(Vec3(0.5, 0.2, 0.5)).code, 3);   // the bubble
  EXPECT_EQ(s.rls->sample(Vec3(0.5, 0.27, 0.5)).code, 2);  // the oil around it
  EXPECT_EQ(s.rls->sample(Vec3(0.05, 0.05, 0.05)).code, 1);
  std::map<int, double> volume;
  for (const auto& r : tracker::contour_regions(*s.rls)) {
    tracker::SurfaceMesh m;
    m.append(r.mesh);
    const auto rep = tracker::validate(m);
    ASSERT_TRUE(rep.ok()) << "region " << r.code << ": " << rep.first_defect();
    volume[r.code] = rep.materials[0].volume;
  }
  const double oil = sphere_volume(0.1) - sphere_volume(0.05), water = 0.4 - sphere_volume(0.1);
  EXPECT_NEAR(volume[1], water, 0.01 * water);  // the layer ends at the domain's walls
  EXPECT_NEAR(volume[2], oil, 0.03 * oil);
}

}  // namespace
}  // namespace meniscus::pipeline
