// Good scene files parse into the values they state, with documented defaults elsewhere.
#include <gtest/gtest.h>

#include "scene_test_util.hpp"

namespace meniscus::pipeline {
namespace {

TEST(SceneParse, SmallSceneValuesAndDefaults) {
  const SceneDesc s = parse_scene(testing::small_scene().dump(), "scene.json", ".");
  EXPECT_EQ(s.name, "small");
  EXPECT_EQ(s.resolution, 32);
  EXPECT_DOUBLE_EQ(s.h(), 1.0 / 32);
  ASSERT_EQ(s.materials.size(), 3u);  // an implicit air material is added
  EXPECT_EQ(s.materials[0].id, tracker::kFirstLiquid);
  EXPECT_EQ(s.materials[1].id, tracker::kFirstLiquid + 1);
  EXPECT_EQ(s.materials[2].name, "air");
  EXPECT_EQ(s.materials[2].id, tracker::kAir);
  EXPECT_DOUBLE_EQ(s.materials[1].density, 900);
  ASSERT_EQ(s.bodies.size(), 2u);
  EXPECT_EQ(s.bodies[1].material, 1);
  EXPECT_EQ(s.bodies[1].pointer, "/bodies/1");
  EXPECT_DOUBLE_EQ(s.bodies[0].radius, 0.15);
  EXPECT_EQ(s.velocity.type, VelocityType::curl_noise);
  EXPECT_EQ(s.velocity.curl_noise.seed, 3u);
  EXPECT_DOUBLE_EQ(s.velocity.curl_noise.scale, 0.8);
  EXPECT_EQ(s.velocity.curl_noise.modes, fluid::CurlNoiseOptions{}.modes);
  EXPECT_EQ(s.time.frames, 3);
  EXPECT_EQ(s.time.substeps, 1);
  EXPECT_EQ(s.output.preview_options.width, 96);
  EXPECT_EQ(s.output.preview_options.height, 72);
  EXPECT_TRUE(s.output.preview);
  EXPECT_TRUE(s.output.meshes);
}

TEST(SceneParse, ShippedScenesAreValid) {
  const std::filesystem::path dir = std::filesystem::path(MENISCUS_SOURCE_DIR) / "scenes";
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".json") continue;
    EXPECT_NO_THROW(load_scene(e.path())) << e.path();
    ++count;
  }
  EXPECT_GE(count, 1);
  const SceneDesc d = load_scene(dir / "default.json");
  int liquids = 0;
  for (const auto& m : d.materials) liquids += m.kind == MaterialKind::liquid;
  EXPECT_GE(liquids, 3);
  EXPECT_EQ(d.time.frames, 48);
  EXPECT_EQ(d.velocity.type, VelocityType::curl_noise);
}

TEST(SceneParse, MissingFileSaysSo) {
  try {
    load_scene("no/such/scene.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "no/such/scene.json: cannot open scene file: No such file or directory");
  }
}

TEST(SceneParse, MeshFilesResolveAgainstTheSceneFolder) {
  nlohmann::json j = testing::small_scene();
  j["bodies"][1] = {{"shape", "mesh"}, {"file", "meshes/cup.obj"}, {"material", "oil"}, {"scale", 0.5}};
  const SceneDesc s = parse_scene(j.dump(), "scene.json", "scenes/x");
  EXPECT_EQ(s.bodies[1].file, std::filesystem::path("scenes/x/meshes/cup.obj"));
  EXPECT_DOUBLE_EQ(s.bodies[1].scale, 0.5);
}


TEST(SceneParse, ErasedLiquidBecomesDropletsWhereNoVolumeControlGivesItBack) {
  nlohmann::json j = testing::small_scene();
  EXPECT_DOUBLE_EQ(parse_scene(j.dump(), "scene.json", ".").tracker.options.topology_options.shed_erased, 0.001);
  j["velocity"] = {{"type", "fluid"}};
  EXPECT_DOUBLE_EQ(parse_scene(j.dump(), "scene.json", ".").tracker.options.topology_options.shed_erased, 0.0);
  j["velocity"]["volume_control"] = 0;
  EXPECT_DOUBLE_EQ(parse_scene(j.dump(), "scene.json", ".").tracker.options.topology_options.shed_erased, 0.001);
  j["velocity"]["volume_control"] = 0.015;
  j["tracker"] = {{"topology", {{"shed_erased", 0.01}}}};
  EXPECT_DOUBLE_EQ(parse_scene(j.dump(), "scene.json", ".").tracker.options.topology_options.shed_erased, 0.01);
}

TEST(SceneParse, TangledSheetsGoOnTheHCellsWhereNoVolumeControlGivesTheLiquidBack) {
  nlohmann::json j = testing::small_scene();
  const auto topology = [&] { return parse_scene(j.dump(), "scene.json", ".").tracker.options.topology_options; };
  EXPECT_TRUE(topology().tangled_on_h);
  EXPECT_TRUE(topology().tangled.near_air);
  j["velocity"] = {{"type", "fluid"}};
  EXPECT_FALSE(topology().tangled_on_h);
  j["tracker"] = {{"topology", {{"tangled_sheets", {{"enabled", true}, {"near_air", false}, {"reach", 3}}}}}};
  EXPECT_TRUE(topology().tangled_on_h);
  EXPECT_FALSE(topology().tangled.near_air);
  EXPECT_DOUBLE_EQ(topology().tangled.reach, 3.0);
}

}  // namespace
}  // namespace meniscus::pipeline
