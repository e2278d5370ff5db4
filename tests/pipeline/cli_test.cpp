// The meniscus executable end to end: exit codes, messages, and the output layout.
#include <gtest/gtest.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "pipeline/mesh_io.hpp"
#include "pipeline/output_files.hpp"
#include "render/image.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "cli_util.hpp"
#include "scene_test_util.hpp"

extern char** environ;

namespace meniscus::pipeline {
namespace {

using testing::file_bytes;
using testing::Result;
using testing::run;
using testing::shell;

TEST(Cli, VersionAndHelp) {
  EXPECT_EQ(run("--version").code, 0);
  const Result help = run("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.output.find("run"), std::string::npos);
  EXPECT_NE(help.output.find("validate"), std::string::npos);
  EXPECT_EQ(run("").code, 2);                 // a subcommand is required
  EXPECT_EQ(run("run").code, 2);              // SCENE is required
  EXPECT_EQ(run("frobnicate x").code, 2);
}

TEST(Cli, ValidateGoodAndBadScenes) {
  testing::TempDir dir;
  const auto good = dir.write("good.json", testing::small_scene().dump());
  const Result ok = run("validate " + good.string());
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_NE(ok.output.find("scene small"), std::string::npos) << ok.output;

  auto j = testing::small_scene();
  j["materials"][0]["densty"] = 1;
  j["bodies"][0]["shape"] = "spehre";
  const auto bad = dir.write("bad.json", j.dump());
  const Result r = run("validate " + bad.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("error: " + bad.string() + ": /materials/0/densty: unknown key; did you mean \"density\"?"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/bodies/0/shape"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 2) << r.output;  // one line each
  EXPECT_EQ(run("validate " + (dir.path() / "absent.json").string()).code, 2);
}

TEST(Cli, RunWritesTheOutputLayout) {
  testing::TempDir dir;
  const auto scene = dir.write("s.json", testing::small_scene().dump());
  const auto out = dir.path() / "out";
  const Result r = run("run " + scene.string() + " -q -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(r.output.empty()) << r.output;  // -q
  for (int f = 0; f < 3; ++f) {
    const std::string n = std::to_string(f);
    EXPECT_TRUE(std::filesystem::exists(out / "preview" / ("frame_000" + n + ".png")));
    EXPECT_TRUE(std::filesystem::exists(out / "mesh" / ("water_000" + n + ".ply")));
    EXPECT_TRUE(std::filesystem::exists(out / "mesh" / ("oil_000" + n + ".ply")));
  }
  std::ifstream png(out / "preview" / "frame_0002.png", std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(png), {}};
  const render::Image img = render::decode_png(bytes);
  EXPECT_EQ(img.width, 96);
  EXPECT_EQ(img.height, 72);
  std::ifstream stats(out / "stats.jsonl");
  int lines = 0;
  for (std::string l; std::getline(stats, l); ++lines) {
    const auto j = nlohmann::json::parse(l);
    EXPECT_EQ(j["frame"], lines);
    EXPECT_GT(j["materials"]["water"]["volume"].get<double>(), 0.0);
    EXPECT_TRUE(j["seconds"].contains("preview"));
  }
  EXPECT_EQ(lines, 3);
}

TEST(Cli, FramesRangeAndBadArguments) {
  testing::TempDir dir;
  const auto scene = dir.write("s.json", testing::small_scene().dump());
  const auto out = dir.path() / "o";
  const Result r = run("run " + scene.string() + " --frames 1-2 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out / "preview" / "frame_0000.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "preview" / "frame_0002.png"));
  EXPECT_NE(r.output.find("wrote 2 frames"), std::string::npos) << r.output;

  const Result range = run("run " + scene.string() + " --frames 2-9 -o " + out.string());
  EXPECT_EQ(range.code, 2);
  EXPECT_NE(range.output.find("--frames 2-9: expected a range inside 0-2"), std::string::npos) << range.output;
  EXPECT_EQ(run("run " + scene.string() + " --frames x -o " + out.string()).code, 2);
  EXPECT_EQ(run("run " + scene.string() + " --threads 0 -o " + out.string()).code, 2);

  const auto blocker = dir.write("file", "x");
  const Result unwritable = run("run " + scene.string() + " -o " + (blocker / "sub").string());
  EXPECT_EQ(unwritable.code, 2);
  EXPECT_NE(unwritable.output.find("cannot create output folder"), std::string::npos) << unwritable.output;
}

TEST(Cli, FramesOfAnyLengthGetOneShortError) {
  testing::TempDir dir;
  const auto scene = dir.write("s.json", testing::small_scene().dump());
  const std::string out = " -o " + (dir.path() / "o").string();
  // Past INT_MAX std::stoi threw (exit 1); 100000 digits overflowed std::regex's stack.
  const Result big = run("run " + scene.string() + " --frames 99999999999999999999" + out);
  EXPECT_EQ(big.code, 2) << big.output;
  EXPECT_NE(big.output.find("--frames 99999999999999999999: expected A-B or A"), std::string::npos) << big.output;
  const Result huge = run("run " + scene.string() + " --frames " + std::string(100000, '1') + out);
  EXPECT_EQ(huge.code, 2);
  EXPECT_LT(huge.output.size(), 200u) << huge.output.substr(0, 300);
}

// §3.2 / §7 in a fluid scene: oil drops trapped in water become RLS regions at the first frame
// and rise as regions; the stats count the conversion, book it as handed over, and the oil's
// volume (mesh plus regions) does not jump.
TEST(Cli, TrappedOilDropsRiseAsRegionsWithoutLosingVolume) {
  testing::TempDir dir;
  nlohmann::json j = nlohmann::json::parse(file_bytes(std::filesystem::path(MENISCUS_SOURCE_DIR) / "scenes/oil_droplets.json"));
  j["time"]["frames"] = 4;
  j["output"] = {{"image_size", {48, 54}}};
  const auto scene = dir.write("drops.json", j.dump());
  const auto out = dir.path() / "out";
  const Result r = run("run " + scene.string() + " --check -q -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream stats(out / "stats.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(stats, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_FALSE(lines[0].contains("interconversion"));
  EXPECT_EQ(lines[1]["interconversion"]["to_rls"], 3) << lines[1].dump();
  const double oil0 = lines[0]["materials"]["oil"]["volume"].get<double>();
  EXPECT_LT(lines[1]["materials"]["oil"]["volume_change"]["conversion"].get<double>(), -0.9 * oil0)
      << "S handed the drops over";
  for (size_t f = 1; f < lines.size(); ++f) {
    EXPECT_NEAR(lines[f]["materials"]["oil"]["volume"].get<double>(), oil0, 0.01 * oil0) << "frame " << f;
  }
}

TEST(Cli, TinyPiecesBecomeParticlesThatAreCountedDrawnAndExported) {
  testing::TempDir dir;
  nlohmann::json j = testing::small_scene();
  j["bodies"][1] = {{"shape", "sphere"}, {"center", {0.8, 0.5, 0.5}}, {"radius", 0.04}, {"material", "oil"}};
  j["velocity"] = {{"type", "rotation"}, {"center", {0.5, 0.5, 0.5}}, {"axis", {0, 0, 1}}, {"period", 4}};
  j["time"]["frames"] = 4;
  const auto scene = dir.write("drop.json", j.dump());
  const auto out = dir.path() / "out";
  const Result r = run("run " + scene.string() + " -q -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  // Under (2.5 h)^3, the oil drop is a particle from frame 1 on: gone from S, kept in the stats.
  const double body = 4.0 / 3.0 * M_PI * 0.04 * 0.04 * 0.04;
  std::ifstream stats(out / "stats.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(stats, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_FALSE(lines[0]["materials"]["oil"].contains("particles"));
  for (int f = 1; f < 4; ++f) {
    const auto& oil = lines[f]["materials"]["oil"];
    EXPECT_EQ(oil["triangles"], 0) << f;
    EXPECT_EQ(oil["particles"], 1) << f;
    EXPECT_NEAR(oil["particle_volume"].get<double>(), body, 0.2 * body) << f;
  }
  EXPECT_EQ(lines[1]["particles"]["spawned"], 1);
  // A point cloud per frame with the particle's radius; none for frame 0, which has the mesh.
  EXPECT_FALSE(std::filesystem::exists(out / "mesh" / "oil_particles_0000.ply"));
  const std::string ply = file_bytes(out / "mesh" / "oil_particles_0003.ply");
  EXPECT_NE(ply.find("property float radius"), std::string::npos);
  EXPECT_NE(ply.find("element vertex 1\n"), std::string::npos);
  EXPECT_EQ(ply.size() - (ply.find("end_header\n") + 11), 7 * sizeof(float)) << "x y z radius vx vy vz";
  // Drawn: the preview has oil-coloured pixels where the particle is.
  const std::string png = file_bytes(out / "preview" / "frame_0003.png");
  const auto img = render::decode_png(std::vector<std::uint8_t>(png.begin(), png.end()));
  int oil_pixels = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const auto c = img.pixel(x, y);
      oil_pixels += c[0] > 128 && c[1] > 80 && c[2] < 64;
    }
  }
  EXPECT_GT(oil_pixels, 0);
  // `render` draws them again from the cache: the same preview.
  const Result again = run("render " + scene.string() + " -q -o " + out.string());
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_TRUE(file_bytes(out / "preview" / "frame_0003.png") == png) << "the particle is drawn from mesh/ as in the run";
}

TEST(Cli, AMeshFileThatIsADeviceIsAnErrorNotAHang) {
  testing::TempDir dir;
  nlohmann::json j = testing::small_scene();
  j["bodies"][1] = {{"shape", "mesh"}, {"file", "/dev/zero"}, {"material", "oil"}};
  const auto scene = dir.write("zero.json", j.dump());
  // `timeout` turns a hang into exit code 124 instead of the suite's 600 s limit.
  const Result r = shell("timeout 60 " + std::string(MENISCUS_EXE) + " validate " + scene.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/dev/zero"), std::string::npos) << r.output;
}

TEST(Cli, RlsBodiesAppearInTheMeshOutput) {
  testing::TempDir dir;
  auto j = testing::small_scene();
  j["bodies"][1]["representation"] = "rls";
  const auto scene = dir.write("s.json", j.dump());
  const auto out = dir.path() / "r";
  const Result r = run("run " + scene.string() + " -q -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out / "mesh" / "oil_0002.ply"));
  std::ifstream stats(out / "stats.jsonl");
  std::string line;
  std::getline(stats, line);
  const double v = nlohmann::json::parse(line)["materials"]["oil"]["volume"].get<double>();
  const double exact = 4.0 / 3.0 * M_PI * 0.12 * 0.12 * 0.12;
  EXPECT_NEAR(v, exact, 0.06 * exact);  // marching cubes at r = 3.8 h
}

// Every scene the project ships is a valid scene file (the paper's scenes and their _small
// variants included).
TEST(Cli, EveryShippedSceneValidates) {
  int scenes = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(MENISCUS_SOURCE_DIR) / "scenes")) {
    if (e.path().extension() != ".json") continue;
    const Result r = run("validate " + e.path().string());
    EXPECT_EQ(r.code, 0) << e.path().filename() << ": " << r.output;
    ++scenes;
  }
  EXPECT_GE(scenes, 20);
}

// The paper's Fig. 12 in pure-RLS mode: the water layer (against the walls), the oil balls and
// the falling hemispheres are all regions; every exported mesh is closed, and the water holds
// its volume.
TEST(Cli, PureRlsOilBallsExportClosedMeshes) {
  testing::TempDir dir;
  auto j = nlohmann::json::parse(file_bytes(std::filesystem::path(MENISCUS_SOURCE_DIR) / "scenes/oil_balls_small.json"));
  j["tracker"] = {{"representation", "rls"}};
  j["output"].erase("render");
  const auto scene = dir.write("s.json", j.dump());
  const auto out = dir.path() / "r";
  const Result r = run("run " + scene.string() + " --resolution 32 --frames 0-12 -q -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const std::string name : {"water_0012.ply", "oil_0012.ply"}) {
    const tracker::SurfaceMesh m = load_mesh_file(out / "mesh" / name, tracker::kFirstLiquid);
    const tracker::MeshReport rep = tracker::validate(m);
    EXPECT_TRUE(rep.ok()) << name << ": " << rep.first_defect();
  }
  std::ifstream stats(out / "stats.jsonl");
  std::vector<double> water;
  for (std::string line; std::getline(stats, line);) {
    const auto f = nlohmann::json::parse(line);
    EXPECT_EQ(f["materials"]["water"]["triangles"].get<int>() > 0, true);
    water.push_back(f["materials"]["water"]["volume"].get<double>());
  }
  ASSERT_EQ(water.size(), 13u);
  EXPECT_NEAR(water.back(), water.front(), 0.02 * water.front());
}

TEST(Cli, TurntablesOrbitTheCameraWithEitherRenderer) {
  testing::TempDir dir;
  for (const char* renderer : {"preview", "render"}) {
    auto j = testing::small_scene();
    j["output"]["turntable"] = {{"frames", 4}, {"frame", 1}, {"renderer", renderer}};
    j["output"]["render"] = {{"enabled", false}, {"spp", 2}, {"image_size", {32, 24}}};
    const auto scene = dir.write(std::string(renderer) + ".json", j.dump());
    const auto out = dir.path() / renderer;
    const Result r = run("run " + scene.string() + " -q -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    std::vector<std::vector<std::uint8_t>> frames;
    for (int k = 0; k < 4; ++k) {
      std::ifstream in(out / "turntable" / ("frame_000" + std::to_string(k) + ".png"), std::ios::binary);
      frames.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      EXPECT_GT(frames.back().size(), 8u) << renderer << " " << k;
    }
    EXPECT_NE(frames[0], frames[1]) << renderer;  // the camera moved
    EXPECT_FALSE(std::filesystem::exists(out / "render" / "frame_0000.png"));
  }
}

TEST(Cli, PathTracedFramesAsPngAndHdr) {
  testing::TempDir dir;
  auto j = testing::small_scene();
  j["output"]["render"] = {{"spp", 4}, {"image_size", {40, 30}}, {"hdr", true}, {"progressive", true}};
  const auto scene = dir.write("s.json", j.dump());
  const auto out = dir.path() / "pt";
  const Result r = run("run " + scene.string() + " -q --frames 2 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream png(out / "render" / "frame_0002.png", std::ios::binary), hdr(out / "render" / "frame_0002.hdr", std::ios::binary);
  const render::Image img = render::decode_png({std::istreambuf_iterator<char>(png), {}});
  EXPECT_EQ(img.width, 40);
  const render::RadianceImage rad = render::decode_hdr({std::istreambuf_iterator<char>(hdr), {}});
  EXPECT_EQ(rad.height, 30);
  EXPECT_GT(rad.mean().maxCoeff(), 0.0f);
}

TEST(Cli, CheckFlagRunsClean) {
  testing::TempDir dir;
  const auto scene = dir.write("s.json", testing::small_scene().dump());
  const Result r = run("run " + scene.string() + " --check -q --threads 1 -o " + (dir.path() / "c").string());
  EXPECT_EQ(r.code, 0) << r.output;
}

// The paper's three topology events side by side: two water spheres pushed together merge,
// an oil and a syrup sphere pushed together touch without merging, and a stretched water
// dumbbell pinches in two; --check validates after every topology pass.
TEST(Cli, MergeSplitSceneMergesTouchesAndPinches) {
  testing::TempDir dir;
  const std::filesystem::path out = dir.path() / "ms";
  const Result r = run("run " + std::string(MENISCUS_SOURCE_DIR) + "/scenes/merge_split.json --check -q -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  auto components = [&](const std::string& name) {
    const tracker::SurfaceMesh m = load_mesh_file(out / "mesh" / (name + "_0024.ply"), tracker::kFirstLiquid);
    const tracker::MeshReport rep = tracker::validate(m);
    EXPECT_TRUE(rep.ok()) << name << ": " << rep.first_defect();
    return rep.materials.empty() ? 0 : static_cast<int>(rep.materials[0].component_volumes.size());
  };
  EXPECT_EQ(components("water"), 3);  // the merged pair and the dumbbell's two halves
  EXPECT_EQ(components("oil"), 1);
  EXPECT_EQ(components("syrup"), 1);
  // Oil and syrup share a contact interface: coincident vertices.
  const tracker::SurfaceMesh oil = load_mesh_file(out / "mesh" / "oil_0024.ply", tracker::kFirstLiquid);
  const tracker::SurfaceMesh syrup = load_mesh_file(out / "mesh" / "syrup_0024.ply", tracker::kFirstLiquid);
  int shared = 0;
  for (const auto& p : oil.positions()) {
    for (const auto& q : syrup.positions()) shared += (p - q).norm() < 1e-6;
  }
  EXPECT_GT(shared, 10);
}

// Water sloshing in a glass under tilted gravity, driven by the fluid solver: the frames,
// meshes and the solver's figures are written, the water stays inside the glass, and the
// meshes do not depend on the thread count.
TEST(Cli, FluidSceneInAGlassIsDeterministicAndStaysInTheGlass) {
  testing::TempDir dir;
  auto j = testing::small_scene();
  j["materials"] = nlohmann::json::parse(R"([
    {"name": "glass", "kind": "solid"},
    {"name": "water", "kind": "liquid", "density": 1000}])");
  j["bodies"] = nlohmann::json::parse(R"([
    {"shape": "glass", "center": [0.5, 0.05, 0.5], "radius": 0.35, "height": 0.7, "wall": 0.06, "base": 0.06,
     "material": "glass"},
    {"shape": "cylinder", "center": [0.5, 0.11, 0.5], "radius": 0.29, "height": 0.3, "material": "water"}])");
  j["velocity"] = nlohmann::json::parse(R"({"type": "fluid", "resolution": 24, "gravity": [-4, -9.81, 0]})");
  j["time"] = {{"fps", 24}, {"frames", 5}};
  const auto scene = dir.write("glass.json", j.dump());
  for (int threads : {1, 2}) {
    const auto out = dir.path() / ("t" + std::to_string(threads));
    const Result r = run("run " + scene.string() + " -q --threads " + std::to_string(threads) + " -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
  }
  for (int f = 0; f < 5; ++f) {
    const std::string name = "mesh/water_000" + std::to_string(f) + ".ply";
    std::ifstream a(dir.path() / "t1" / name, std::ios::binary), b(dir.path() / "t2" / name, std::ios::binary);
    const std::string sa{std::istreambuf_iterator<char>(a), {}}, sb{std::istreambuf_iterator<char>(b), {}};
    ASSERT_FALSE(sa.empty());
    EXPECT_EQ(sa, sb) << name << " differs between 1 and 2 threads";
  }
  std::ifstream stats(dir.path() / "t1" / "stats.jsonl");
  std::string line, last;
  while (std::getline(stats, line)) last = line;
  const auto js = nlohmann::json::parse(last);
  ASSERT_TRUE(js.contains("fluid")) << last;
  EXPECT_GT(js["fluid"]["max_speed"].get<double>(), 0.05);
  EXPECT_LT(js["fluid"]["worst_relative_residual"].get<double>(), 1e-5);
  EXPECT_GT(js["seconds"]["fluid_project"].get<double>(), 0.0);
  ASSERT_TRUE(js.contains("quality")) << last;  // the mesh quality pass ran
  EXPECT_GT(js["quality"]["smoothed"].get<double>(), 0.0);
  // The water's mesh stays within the glass's inner radius (plus a fluid cell of grazing).
  const tracker::SurfaceMesh water = load_mesh_file(dir.path() / "t1" / "mesh/water_0004.ply", tracker::kFirstLiquid);
  double worst = 0;
  for (const auto& p : water.positions()) worst = std::max(worst, std::hypot(p.x() - 0.5, p.z() - 0.5));
  EXPECT_LT(worst, 0.29 + 1.0 / 24) << "water left the glass";
  EXPECT_GT(worst, 0.2);
}

// The same glass as a mesh file (voxelized into face fractions) holds the water too.
TEST(Cli, FluidSceneInAMeshFileGlass) {
  testing::TempDir dir;
  const tracker::SurfaceMesh glass = tracker::make_lathe(
      Vec3(0.5, 0.05, 0.5), {{0, 0}, {0.35, 0}, {0.35, 0.7}, {0.29, 0.7}, {0.29, 0.06}, {0, 0.06}}, 96, tracker::kSolid);
  const auto bytes = encode_ply(glass.material_mesh(tracker::kSolid));
  std::ofstream(dir.path() / "glass.ply", std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  auto j = testing::small_scene();
  j["materials"] = nlohmann::json::parse(R"([
    {"name": "glass", "kind": "solid"},
    {"name": "water", "kind": "liquid", "density": 1000}])");
  j["bodies"] = nlohmann::json::parse(R"([
    {"shape": "mesh", "file": "glass.ply", "material": "glass"},
    {"shape": "cylinder", "center": [0.5, 0.11, 0.5], "radius": 0.29, "height": 0.3, "material": "water"}])");
  j["velocity"] = nlohmann::json::parse(R"({"type": "fluid", "resolution": 24, "gravity": [-4, -9.81, 0]})");
  j["time"] = {{"fps", 24}, {"frames", 5}};
  const auto scene = dir.write("glass.json", j.dump());
  const Result r = run("run " + scene.string() + " -q -o " + (dir.path() / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const tracker::SurfaceMesh water =
      load_mesh_file(dir.path() / "out" / "mesh/water_0004.ply", tracker::kFirstLiquid);
  double worst = 0, lowest = 1;
  for (const auto& p : water.positions()) {
    worst = std::max(worst, std::hypot(p.x() - 0.5, p.z() - 0.5));
    lowest = std::min(lowest, p.y());
  }
  EXPECT_LT(worst, 0.29 + 1.0 / 24) << "water left the glass";
  EXPECT_GT(lowest, 0.11 - 1.0 / 24) << "water went through the base";
}

}  // namespace
}  // namespace meniscus::pipeline

namespace meniscus::pipeline {
namespace {

TEST(Cli, APreviewOfTheCocktailAtLowResolutionWritesAContactSheet) {
  testing::TempDir dir;
  const Result r = run("run " + std::string(MENISCUS_SOURCE_DIR) + "/scenes/cocktail_glass.json --resolution 32 "
                       "--image-size 320x240 --sheet -q -o " + dir.path().string());
  ASSERT_EQ(r.code, 0) << r.output;
  const render::Image preview = render::decode_png(
      [&] { const std::string b = file_bytes(dir.path() / "preview" / "frame_0000.png"); return std::vector<std::uint8_t>(b.begin(), b.end()); }());
  EXPECT_EQ(preview.width, 320);
  EXPECT_EQ(preview.height, 240);
  const std::string sheet_bytes = file_bytes(dir.path() / "contact_sheet.png");
  const render::Image sheet = render::decode_png(std::vector<std::uint8_t>(sheet_bytes.begin(), sheet_bytes.end()));
  EXPECT_EQ(sheet.width, 2 * (240 + 4) + 4);  // two frames, one row
  EXPECT_EQ(sheet.height, 180 + 18 + 2 * 4);
}

TEST(Cli, RenderRedrawsTheImagesFromTheMeshCacheAndLeavesMeshesAndStats) {
  testing::TempDir dir;
  nlohmann::json j = testing::small_scene();
  const auto scene = dir.write("small.json", j.dump());
  const std::string out = (dir.path() / "out").string();
  ASSERT_EQ(run("run " + scene.string() + " -q -o " + out).code, 0);
  const auto mesh = dir.path() / "out" / "mesh";
  const std::string water = file_bytes(mesh / "water_0002.ply"), stats = file_bytes(dir.path() / "out" / "stats.jsonl");
  const std::string before = file_bytes(dir.path() / "out" / "preview" / "frame_0002.png");
  // The same frames from a camera elsewhere.
  j["camera"] = {{"position", {2.0, 1.5, 0.5}}, {"look_at", {0.5, 0.5, 0.5}}};
  const auto moved = dir.write("small_moved.json", j.dump());
  const Result r = run("render " + moved.string() + " --frames 1-2 -q -o " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(file_bytes(dir.path() / "out" / "preview" / "frame_0002.png"), before);
  EXPECT_EQ(file_bytes(mesh / "water_0002.ply"), water);
  EXPECT_EQ(file_bytes(dir.path() / "out" / "stats.jsonl"), stats);
  // The unchanged scene draws frame 2 exactly as the run did.
  ASSERT_EQ(run("render " + scene.string() + " --frames 2 -q -o " + out).code, 0);
  EXPECT_EQ(file_bytes(dir.path() / "out" / "preview" / "frame_0002.png"), before);
}

TEST(Cli, ProgressJsonWritesOneObjectPerFrame) {
  testing::TempDir dir;
  const auto scene = dir.write("small.json", testing::small_scene().dump());
  const Result r = run("run " + scene.string() + " --progress json -o " + (dir.path() / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::istringstream lines(r.output);
  std::string line;
  int frames = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("wrote ", 0) == 0) continue;  // the summary on stdout
    const auto j = nlohmann::json::parse(line, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << line;
    if (j.contains("message")) continue;
    EXPECT_EQ(j["frame"], frames);
    EXPECT_EQ(j["done"], frames + 1);
    EXPECT_EQ(j["total"], 3);
    EXPECT_GE(j["elapsed"].get<double>(), 0.0);
    EXPECT_TRUE(j["seconds"].contains("preview"));
    EXPECT_EQ(j["seconds"].contains("advect"), frames > 0);
    ++frames;
  }
  EXPECT_EQ(frames, 3);
}

TEST(Cli, VideoAssemblesTheFramesWithFfmpeg) {
  testing::TempDir dir;
  const auto scene = dir.write("small.json", testing::small_scene().dump());
  const std::string out = (dir.path() / "out").string();
  EXPECT_EQ(run("video " + scene.string() + " -o " + out).code, 2);  // nothing to assemble yet
  ASSERT_EQ(run("run " + scene.string() + " -q -o " + out).code, 0);
  const Result r = run("video " + scene.string() + " --fps 12 -o " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  // What a player sees: ffprobe decodes every frame of the H.264 stream.
  const Result probe = shell("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                           "stream=codec_name,nb_read_frames,r_frame_rate -of csv=p=0 " + out + "/preview.mp4");
  EXPECT_NE(probe.output.find("h264,12/1,3"), std::string::npos) << probe.output;
  // A gap in the frames is refused, and nothing is left half-written.
  std::filesystem::remove(dir.path() / "out" / "preview" / "frame_0001.png");
  const Result gap = run("video " + scene.string() + " -o " + out);
  EXPECT_EQ(gap.code, 2);
  EXPECT_NE(gap.output.find("frame_0001.png: missing"), std::string::npos) << gap.output;
  for (const auto& e : std::filesystem::directory_iterator(dir.path() / "out")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST(Cli, SigtermEndsTheRunAfterAWholeFrameWithExit130) {
  testing::TempDir dir;
  nlohmann::json j = testing::small_scene();
  j["resolution"] = 64;
  j["time"]["frames"] = 2000;  // far longer than the test waits
  const auto scene = dir.write("long.json", j.dump());
  const auto out = dir.path() / "out";
  std::vector<std::string> args{MENISCUS_EXE, "run", scene.string(), "-q", "-o", out.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  // Wait for a few frames, then ask it to stop in the middle of whatever it is doing.
  auto lines = [&] {
    std::ifstream in(out / "stats.jsonl");
    return std::count(std::istreambuf_iterator<char>(in), {}, '\n');
  };
  for (int i = 0; i < 600 && lines() < 3; ++i) usleep(50000);
  kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const long written = lines();
  EXPECT_GE(written, 3);
  EXPECT_LT(written, 2000);
  // Every frame it wrote is whole: a stats line and a decodable preview each, no temporary files.
  long previews = 0;
  for (const auto& e : std::filesystem::directory_iterator(out / "preview")) {
    const std::string b = file_bytes(e.path());
    EXPECT_NO_THROW(render::decode_png(std::vector<std::uint8_t>(b.begin(), b.end()))) << e.path();
    ++previews;
  }
  EXPECT_EQ(previews, written);
  for (const auto& folder : {out, out / "preview", out / "mesh"}) {
    for (const auto& e : std::filesystem::directory_iterator(folder)) {
      EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
    }
  }
  std::ifstream in(out / "stats.jsonl");
  std::string line, last;
  while (std::getline(in, line)) last = line;
  EXPECT_FALSE(nlohmann::json::parse(last, nullptr, false).is_discarded()) << last;
  // A checkpoint of the last whole frame, and --resume goes on from it.
  const int last_frame = static_cast<int>(written) - 1;
  EXPECT_TRUE(std::filesystem::exists(out / "checkpoint" / frame_file_name("checkpoint_", last_frame, ".bin")));
  const Result more = run("run " + scene.string() + " -o " + out.string() + " --resume --frames 0-" +
                          std::to_string(last_frame + 2));
  EXPECT_EQ(more.code, 0) << more.output;
  EXPECT_NE(more.output.find("wrote 2 frames"), std::string::npos) << more.output;
  EXPECT_NE(more.output.find("from the checkpoint of frame " + std::to_string(last_frame)), std::string::npos)
      << more.output;
}

TEST(Cli, RenderWithoutARunAndBadImageSizesSayWhatIsWrong) {
  testing::TempDir dir;
  const auto scene = dir.write("small.json", testing::small_scene().dump());
  const Result none = run("render " + scene.string() + " -o " + (dir.path() / "empty").string());
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.output.find("run the scene first"), std::string::npos) << none.output;
  for (const char* bad : {"10x10", "320", "320x", "x240", "320x240x2", "99999x240"}) {
    const Result r = run("run " + scene.string() + " --image-size " + bad);
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_NE(r.output.find("--image-size"), std::string::npos) << r.output;
  }
  EXPECT_EQ(run("run " + scene.string() + " --resolution 4").code, 2);
}

}  // namespace
}  // namespace meniscus::pipeline
