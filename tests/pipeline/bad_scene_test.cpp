// Every bad scene gets located one-line errors that say what was expected; all are collected.
#include <gtest/gtest.h>

#include <cstdlib>
#include <functional>
#include <sstream>

#include "scene_test_util.hpp"

namespace meniscus::pipeline {
namespace {

using nlohmann::json;
using testing::parse_errors;
using testing::small_scene;

struct BadCase {
  const char* name;
  std::function<void(json&)> edit;
  const char* expected;
};

const BadCase kCases[] = {
    {"misspelled key", [](json& j) { j["materials"][0]["densty"] = 900; },
     R"(scene.json: /materials/0/densty: unknown key; did you mean "density"?)"},
    {"misspelled top-level key", [](json& j) { j["resolutoin"] = 32; },
     R"(/resolutoin: unknown key; did you mean "resolution"?)"},
    {"missing materials", [](json& j) { j.erase("materials"); }, "/materials: missing; expected an array"},
    {"resolution as string", [](json& j) { j["resolution"] = "64"; },
     "/resolution: expected an integer in [8, 8192], got a string"},
    {"resolution too small", [](json& j) { j["resolution"] = 4; },
     "/resolution: expected an integer in [8, 8192], got 4"},
    {"fractional resolution", [](json& j) { j["resolution"] = 64.5; }, "got 64.5"},
    {"impossible resolution", [](json& j) { j["resolution"] = 8192; },
     "/resolution: 8192 would need about"},
    {"negative density", [](json& j) { j["materials"][0]["density"] = -5; },
     "/materials/0/density: expected a number > 0, got -5"},
    {"infinite radius", [](json& j) { j["bodies"][0]["radius"] = std::numeric_limits<double>::infinity(); },
     "/bodies/0/radius: expected a number > 0"},
    {"colour out of range", [](json& j) { j["materials"][1]["color"] = {1.5, 0, 0}; },
     "/materials/1/color/0: expected a number in [0, 1], got 1.5"},
    {"colour of two numbers", [](json& j) { j["materials"][1]["color"] = {1, 0}; },
     "/materials/1/color: expected an array of 3 numbers, got an array of 2"},
    {"unknown material", [](json& j) { j["bodies"][1]["material"] = "oli"; },
     R"(/bodies/1/material: unknown material "oli"; did you mean "oil"?)"},
    {"duplicate material", [](json& j) { j["materials"][1]["name"] = "water"; },
     R"(/materials/1/name: duplicate material name "water")"},
    {"two air materials", [](json& j) {
       j["materials"].push_back({{"name", "a1"}, {"kind", "air"}});
       j["materials"].push_back({{"name", "a2"}, {"kind", "air"}});
     }, "/materials/3/kind: a second air material"},
    {"misspelled kind", [](json& j) { j["materials"][0]["kind"] = "liqud"; },
     R"(/materials/0/kind: "liqud" is not one of "liquid", "air", "solid"; did you mean "liquid"?)"},
    {"inverted domain", [](json& j) { j["domain"]["max"] = {1, -1, 1}; },
     "/domain/max: expected max > min on every axis"},
    {"body outside domain", [](json& j) { j["bodies"][0]["center"] = {0.95, 0.5, 0.5}; },
     "/bodies/0/center: body extends outside the domain"},
    {"misspelled shape", [](json& j) { j["bodies"][0]["shape"] = "spere"; }, R"(did you mean "sphere"?)"},
    {"box with max below min", [](json& j) {
       j["bodies"][1] = {{"shape", "box"}, {"min", {0.5, 0.5, 0.5}}, {"max", {0.6, 0.4, 0.6}}, {"material", "oil"}};
     }, "/bodies/1/max: expected max > min on every axis"},
    {"layer above the domain", [](json& j) {
       j["bodies"][1] = {{"shape", "layer"}, {"height", 2.0}, {"material", "oil"}};
     }, "/bodies/1/height: expected a height inside the domain"},
    {"misspelled velocity type", [](json& j) { j["velocity"]["type"] = "curl_nosie"; },
     R"(/velocity/type: "curl_nosie" is not one of "rotation", "enright", "curl_noise", "zones", "fluid"; did you mean "curl_noise"?)"},
    {"fluid resolution too coarse", [](json& j) { j["velocity"] = {{"type", "fluid"}, {"resolution", 3}}; },
     "/velocity/resolution: 3 is too coarse; expected 0 (half the scene's) or 8..2048"},
    {"fluid grid beyond the machine's memory", [](json& j) { j["velocity"] = {{"type", "fluid"}, {"resolution", 2048}}; },
     "/velocity/resolution: a fluid grid of 2048 would need about"},
    {"misspelt fluid key", [](json& j) { j["velocity"] = {{"type", "fluid"}, {"gravty", {0, -9.81, 0}}}; },
     R"(/velocity/gravty: unknown key; did you mean "gravity"?)"},
    {"unknown force type", [](json& j) {
       j["velocity"] = {{"type", "fluid"}, {"forces", {{{"type", "vortex"}}}}};
     }, R"(/velocity/forces/0/type: "vortex" is not one of "rotation")"},
    {"force that ends before it starts", [](json& j) {
       j["velocity"] = {{"type", "fluid"}, {"forces", {{{"type", "rotation"}, {"start", 2}, {"end", 1}}}}};
     }, "/velocity/forces/0/end: expected end > start"},
    {"quality lengths that would fight", [](json& j) { j["tracker"] = {{"quality", {{"min_edge", 0.9}, {"max_edge", 1.2}}}}; },
     "/tracker/quality/max_edge: expected max_edge >= 2 min_edge"},
    {"misspelt topology key", [](json& j) { j["tracker"] = {{"topology", {{"max_grow", 3}}}}; },
     R"(/tracker/topology/max_grow: unknown key; did you mean "max_growth"?)"},
    {"topology band too narrow", [](json& j) { j["tracker"] = {{"topology", {{"band", 1}}}}; },
     "/tracker/topology/band: expected a number in [2, 32], got 1"},
    {"a solid that appears later", [](json& j) { j["bodies"][0]["start"] = 0.5; j["materials"][0]["kind"] = "solid"; },
     "/bodies/0/start: a body that appears later is a liquid body; expected 0 for this one"},
    {"a body that appears after the last frame", [](json& j) { j["bodies"][0]["start"] = 2.5 / 24; },
     "/bodies/0/start: 0.104167 s is after the scene's last frame (0.0833333 s); expected at most that"},
    {"a body that appears after the end", [](json& j) { j["bodies"][0]["start"] = 9; },
     "/bodies/0/start: 9 s is after the scene's last frame (0.0833333 s); expected at most that"},
    {"negative rupture thickness", [](json& j) { j["tracker"] = {{"topology", {{"rupture_thickness", -0.1}}}}; },
     "/tracker/topology/rupture_thickness: expected a number in [0, 2], got -0.1"},
    {"mark crossings not a boolean", [](json& j) { j["tracker"] = {{"topology", {{"mark_crossings", 1}}}}; },
     "/tracker/topology/mark_crossings: expected true or false, got a number"},
    {"type-2 switch not a boolean", [](json& j) { j["tracker"] = {{"topology", {{"type2_on_h", "yes"}}}}; },
     "/tracker/topology/type2_on_h: expected true or false, got a string"},
    {"keep-regions switch not a boolean", [](json& j) { j["tracker"] = {{"topology", {{"keep_regions", 1}}}}; },
     "/tracker/topology/keep_regions: expected true or false, got a number"},
    {"31 liquids",
     [](json& j) {
       for (int i = 0; i < 30; ++i) j["materials"].push_back({{"name", std::to_string(100 + i)}, {"kind", "liquid"}});
     },
     "/materials/31/kind: one liquid too many; a scene has at most 30 liquids"},
    {"tangled-sheet crossings too few",
     [](json& j) { j["tracker"] = {{"topology", {{"tangled_sheets", {{"crossings", 1}}}}}}; },
     "/tracker/topology/tangled_sheets/crossings: expected an integer in [2, 16], got 1"},
    {"tangled-sheet key misspelled",
     [](json& j) { j["tracker"] = {{"topology", {{"tangled_sheets", {{"reech", 4}}}}}}; },
     R"(/tracker/topology/tangled_sheets/reech: unknown key; did you mean "reach"?)"},
    {"restore drift not a boolean", [](json& j) { j["tracker"] = {{"topology", {{"restore_drift", "yes"}}}}; },
     "/tracker/topology/restore_drift: expected true or false, got a string"},
    {"rupture droplets not a boolean", [](json& j) { j["tracker"] = {{"topology", {{"rupture_droplets", "no"}}}}; },
     "/tracker/topology/rupture_droplets: expected true or false, got a string"},
    {"negative topology period", [](json& j) { j["tracker"] = {{"topology", {{"every_substeps", -2}}}}; },
     "/tracker/topology/every_substeps: expected an integer in [0, 1000000], got -2"},
    {"zones without zones", [](json& j) { j["velocity"] = {{"type", "zones"}, {"zones", json::array()}}; },
     "/velocity/zones: expected a non-empty array of zones"},
    {"zone that ends before it starts",
     [](json& j) { j["velocity"] = {{"type", "zones"}, {"zones", {{{"start", 2}, {"end", 1}}}}}; },
     "/velocity/zones/0/end: expected end > start"},
    {"misspelt zone key",
     [](json& j) { j["velocity"] = {{"type", "zones"}, {"zones", {{{"velocty", {1, 0, 0}}}}}}; },
     R"(/velocity/zones/0/velocty: unknown key; did you mean "velocity"?)"},
    {"dumbbell neck wider than its bulbs",
     [](json& j) {
       j["bodies"][0] = {{"shape", "dumbbell"}, {"center", {0.5, 0.5, 0.5}}, {"radius", 0.1}, {"height", 0.2},
                         {"neck", 0.2}, {"material", "water"}};
     },
     "/bodies/0/neck: expected neck <= radius"},
    {"misspelt quality key", [](json& j) { j["tracker"] = {{"quality", {{"smothing", 0.3}}}}; },
     R"(/tracker/quality/smothing: unknown key; did you mean "smoothing"?)"},
    {"negative gravity start", [](json& j) { j["velocity"] = {{"type", "fluid"}, {"gravity_start", -1}}; },
     "/velocity/gravity_start:"},
    {"rls tracker with interconversion", [](json& j) {
       j["tracker"] = {{"representation", "rls"}, {"interconversion", {{"enabled", true}}}};
     }, "/tracker/interconversion/enabled: interconversion needs meshes"},
    {"misspelled tracker representation", [](json& j) { j["tracker"] = {{"representation", "rsl"}}; },
     R"(/tracker/representation: "rsl" is not one of "mesh", "rls"; did you mean "rls"?)"},
    {"misspelled representation", [](json& j) { j["bodies"][0]["representation"] = "rsl"; },
     R"(/bodies/0/representation: "rsl" is not one of "mesh", "rls"; did you mean "rls"?)"},
    {"slot deeper than the sphere", [](json& j) {
       j["bodies"][0] = {{"shape", "slotted_sphere"}, {"center", {0.5, 0.5, 0.5}}, {"radius", 0.2},
                         {"slot_width", 0.05}, {"slot_depth", 0.5}, {"material", "water"}};
     }, "/bodies/0/slot_depth: expected slot_width and slot_depth below the diameter"},
    {"misspelled surface", [](json& j) { j["materials"][0]["surface"] = "difuse"; },
     R"(/materials/0/surface: "difuse" is not one of "dielectric", "diffuse"; did you mean "diffuse"?)"},
    {"glass wall too thick", [](json& j) {
       j["bodies"][0] = {{"shape", "glass"}, {"center", {0.5, 0.1, 0.5}}, {"radius", 0.2}, {"height", 0.5},
                         {"wall", 0.3}, {"base", 0.05}, {"material", "water"}};
     }, "/bodies/0/wall: expected wall < radius and base < height"},
    {"zero spp", [](json& j) { j["output"]["render"] = {{"spp", 0}}; },
     "/output/render/spp: expected an integer in [1, 1048576], got 0"},
    {"misspelled ground key", [](json& j) { j["environment"] = {{"ground", {{"hieght", 0.1}}}}; },
     R"(/environment/ground/hieght: unknown key; did you mean "height"?)"},
    {"missing environment map", [](json& j) { j["environment"] = {{"map", "no_such_sky.hdr"}}; },
     "no_such_sky.hdr: environment map not found"},
    {"misspelled rls scheme", [](json& j) { j["tracker"] = {{"rls_scheme", "bfec"}}; },
     R"(/tracker/rls_scheme: "bfec" is not one of "bfecc", "sl_linear", "sl_cubic"; did you mean "bfecc"?)"},
    {"zero fps", [](json& j) { j["time"]["fps"] = 0; }, "/time/fps: expected a number in (0, 10000], got 0"},
    {"camera looking at itself", [](json& j) { j["camera"] = {{"position", {1, 1, 1}}, {"look_at", {1, 1, 1}}}; },
     "/camera: position and look_at coincide"},
    {"zero image width", [](json& j) { j["output"]["image_size"] = {0, 480}; },
     "/output/image_size/0: expected a number in [16, 8192], got 0"},
    {"scene name with a slash", [](json& j) { j["name"] = "../escape"; }, "/name: expected letters, digits"},
    {"bodies not an array", [](json& j) { j["bodies"] = {{"shape", "sphere"}}; },
     "/bodies: expected an array, got an object"},
    {"boolean as string", [](json& j) { j["output"]["preview"] = "yes"; },
     "/output/preview: expected true or false, got a string"},
};

TEST(BadScene, EachCaseGivesItsLocatedMessage) {
  for (const BadCase& c : kCases) {
    json j = small_scene();
    c.edit(j);
    const std::string errors = parse_errors(j.dump(2));
    EXPECT_NE(errors.find(c.expected), std::string::npos)
        << c.name << "\n  expected: " << c.expected << "\n  got: " << errors;
    // Every line is located: "scene.json: /pointer: ...".
    std::istringstream lines(errors);
    for (std::string line; std::getline(lines, line);) {
      EXPECT_EQ(line.rfind("scene.json: /", 0), 0u) << c.name << ": " << line;
    }
  }
}

TEST(BadScene, AllErrorsAreCollectedNotJustTheFirst) {
  json j = small_scene();
  j["materials"][0]["densty"] = 1;
  j["resolution"] = -1;
  j["bodies"][1]["material"] = "nope";
  j["time"]["fps"] = -24;
  const std::string errors = parse_errors(j.dump());
  EXPECT_EQ(std::count(errors.begin(), errors.end(), '\n') + 1, 4) << errors;
}

TEST(BadScene, SyntaxErrorNamesLineAndColumn) {
  const std::string errors = parse_errors("{\n  \"name\": \"x\",\n  \"resolution\": ,\n}");
  EXPECT_EQ(errors.rfind("scene.json:3:17: invalid JSON", 0), 0u) << errors;
}

TEST(BadScene, NaNIsNotJson) {
  const std::string errors = parse_errors("{\"name\": \"x\", \"resolution\": NaN}");
  EXPECT_EQ(errors.rfind("scene.json:1:", 0), 0u) << errors;
  EXPECT_NE(errors.find("invalid JSON"), std::string::npos);
}

TEST(BadScene, OverflowingNumberIsRejectedAsNotFinite) {
  std::string text = small_scene().dump();
  const std::string key = "\"radius\":0.15";
  text.replace(text.find(key), key.size(), "\"radius\":1e999");
  const std::string errors = parse_errors(text);
  EXPECT_EQ(errors, "scene.json: invalid JSON: number overflow parsing '1e999'") << errors;
}

TEST(BadScene, LongValuesAndKeysAreEchoedAsShortPrefixes) {
  json j = small_scene();
  j["bodies"][0]["shape"] = std::string(5000, 'x');
  j["materials"][0][std::string(5000, 'k')] = 1;
  const std::string errors = parse_errors(j.dump());
  ASSERT_FALSE(errors.empty());
  std::istringstream lines(errors);
  int count = 0;
  for (std::string line; std::getline(lines, line); ++count) EXPECT_LT(line.size(), 200u) << line.substr(0, 300);
  EXPECT_EQ(count, 2) << errors.substr(0, 600);
  EXPECT_NE(errors.find("(5000 characters)"), std::string::npos) << errors.substr(0, 600);
}

// The memory limit is injectable (MENISCUS_MEMORY_LIMIT), so these do not depend on the host.
class MemoryLimit : public ::testing::Test {
 protected:
  void TearDown() override { unsetenv("MENISCUS_MEMORY_LIMIT"); }
};

TEST_F(MemoryLimit, AResolutionBeyondTheLimitIsRejectedAndOneWithinIsNot) {
  json j = small_scene();
  j["resolution"] = 512;  // about 2.4 GiB of grids
  setenv("MENISCUS_MEMORY_LIMIT", "1G", 1);
  const std::string errors = parse_errors(j.dump());
  EXPECT_NE(errors.find("/resolution: 512 would need about"), std::string::npos) << errors;
  EXPECT_NE(errors.find("but 1 GiB is available"), std::string::npos) << errors;
  setenv("MENISCUS_MEMORY_LIMIT", "64G", 1);
  EXPECT_EQ(parse_errors(j.dump()), "");
}

TEST_F(MemoryLimit, ABadLimitIsALocatedInputError) {
  setenv("MENISCUS_MEMORY_LIMIT", "lots", 1);
  const std::string errors = parse_errors(small_scene().dump());
  EXPECT_NE(errors.find("MENISCUS_MEMORY_LIMIT=lots: expected a positive size"), std::string::npos) << errors;
}

TEST(BadScene, RootMustBeAnObject) {
  EXPECT_NE(parse_errors("[1, 2]").find("scene.json: /: expected an object, got an array"), std::string::npos);
}

}  // namespace
}  // namespace meniscus::pipeline
