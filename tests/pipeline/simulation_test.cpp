// Simulation (one frame, as data) and the run loop's sinks: frames advance in index and time,
// every material keeps its volume, the stats line keeps its keys, and every sink is handed
// every frame of the requested range.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "base/binary_stream.hpp"
#include "pipeline/frame_sink.hpp"
#include "pipeline/initial_surfaces.hpp"
#include "pipeline/run_scene.hpp"
#include "pipeline/simulation.hpp"
#include "scene_test_util.hpp"

namespace meniscus::pipeline {
namespace {

SceneDesc small_scene_of(int frames) {
  auto j = testing::small_scene();
  j["time"]["frames"] = frames;
  return parse_scene(j.dump(), "small.json", ".");
}

double volume_of(const FrameStats& stats, const std::string& material) {
  for (const auto& m : stats.materials) {
    if (m.name == material) return m.volume;
  }
  ADD_FAILURE() << "no material " << material << " in frame " << stats.frame;
  return 0.0;
}

std::vector<std::string> keys_of(const nlohmann::ordered_json& object) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : object.items()) keys.push_back(key);
  return keys;
}

TEST(Simulation, StepsAdvanceIndexTimeAndSubstepsAndKeepVolumes) {
  const SceneDesc scene = small_scene_of(4);
  Simulation sim(scene, build_initial_surfaces(scene), {.check = true});  // --check after every pass
  const Frame first = sim.frame();
  EXPECT_EQ(first.index, 0);
  EXPECT_EQ(first.time, 0.0);
  EXPECT_EQ(first.substeps, 0);
  ASSERT_EQ(first.surfaces.materials.size(), 2u);
  EXPECT_FALSE(first.stats.topology || first.stats.quality || first.stats.fluid);  // nothing ran yet
  // The spheres of radius 0.15 and 0.12, meshed at h = 1/32: within 2% of 4/3 pi r^3.
  const double water0 = volume_of(first.stats, "water"), oil0 = volume_of(first.stats, "oil");
  EXPECT_NEAR(water0, 4.0 / 3.0 * std::numbers::pi * std::pow(0.15, 3), 0.02 * water0);
  EXPECT_NEAR(oil0, 4.0 / 3.0 * std::numbers::pi * std::pow(0.12, 3), 0.02 * oil0);
  for (int k = 1; k <= 3; ++k) {
    sim.step();
    const Frame f = sim.frame();
    EXPECT_EQ(f.index, k);
    EXPECT_EQ(sim.frame_index(), k);
    EXPECT_DOUBLE_EQ(f.time, k / 24.0);
    EXPECT_EQ(f.substeps, scene.time.substeps);  // fixed substeps without a CFL limit
    EXPECT_EQ(f.stats.frame, k);
    EXPECT_EQ(f.stats.substeps, f.substeps);
    EXPECT_TRUE(f.stats.topology && f.stats.quality);
    ASSERT_EQ(f.surfaces.materials.size(), 2u);
    // Curl noise is divergence-free: only advection and remeshing error change the volume.
    EXPECT_NEAR(volume_of(f.stats, "water"), water0, 0.01 * water0) << "frame " << k;
    EXPECT_NEAR(volume_of(f.stats, "oil"), oil0, 0.01 * oil0) << "frame " << k;
  }
}

TEST(Simulation, StatsLineKeepsItsKeysInOrder) {
  const SceneDesc scene = small_scene_of(2);
  Simulation sim(scene, build_initial_surfaces(scene));
  sim.step();
  const auto line = nlohmann::ordered_json::parse(sim.frame().stats.to_json_line());
  EXPECT_EQ(keys_of(line), (std::vector<std::string>{"frame", "time", "substeps", "materials", "seconds", "quality",
                                                     "topology"}));
  EXPECT_EQ(keys_of(line["seconds"]), (std::vector<std::string>{"advect", "topology", "improve"}));
  EXPECT_EQ(keys_of(line["quality"]), (std::vector<std::string>{"splits", "collapses", "flips", "smoothed", "pinches",
                                                                "debris", "rejected"}));
  EXPECT_EQ(keys_of(line["topology"]),
            (std::vector<std::string>{"voxelize_seconds", "estimate_seconds", "cell_test_seconds", "remesh_seconds",
                                      "cells_tested", "complex_cells", "regions", "invalid_nodes", "thin_necks",
                                      "distance_seconds", "skipped_regions", "cells_remeshed", "fraction_remeshed",
                                      "growth_rounds", "holes_filled", "reverted", "bookkeeping_seconds",
                                      "overlap_nodes", "self_intersecting_nodes", "refused_regions", "coupled_regions", "absorbed_regions", "coupled_cells",
                                      "ruptured_sheets", "thin_sheet_cells", "ruptured_volume", "crossing_cells",
                                      "shed_volume", "type2_cells", "tangled_vertices", "tangled_cells",
                                      "tangled_type2_cells", "tangled_fallbacks", "staying_regions"}));
  EXPECT_GT(line["topology"]["cells_tested"].get<double>(), 0.0);
  for (const auto& [name, m] : line["materials"].items()) {
    EXPECT_EQ(keys_of(m), (std::vector<std::string>{"triangles", "volume", "area", "volume_change"})) << name;
    EXPECT_EQ(keys_of(m["volume_change"]),
              (std::vector<std::string>{"advection", "topology", "quality", "cleanup", "conversion", "sampled_flux", "rupture", "restoration"}));
  }
}

struct Received {
  int index;
  double time;
  int stats_frame;
  std::vector<std::string> stages;  // the seconds the sinks before it added, among others
};

// A sink that remembers what it was handed, and adds seconds of its own for the stats log.
class RecordingSink final : public FrameSink {
 public:
  explicit RecordingSink(std::vector<Received>& received) : received_(received) {}
  void write(const Frame& frame, FrameStats& stats) override {
    Received r{frame.index, frame.time, stats.frame, {}};
    for (const auto& [stage, s] : stats.seconds) r.stages.push_back(stage);
    received_.push_back(r);
    stats.seconds.emplace_back("recording", 0.25);
  }

 private:
  std::vector<Received>& received_;
};

TEST(RunScene, ACustomSinkReceivesEveryFrameInTheRange) {
  testing::TempDir dir;
  const SceneDesc scene = small_scene_of(5);
  RunOptions opt;
  opt.output_dir = dir.path();
  opt.first_frame = 1;
  opt.last_frame = 3;
  opt.quiet = true;
  std::vector<Received> received;
  FrameSinks extra;
  extra.push_back(std::make_unique<RecordingSink>(received));
  EXPECT_EQ(run_scene(scene, opt, std::move(extra)).frames_written, 3);

  ASSERT_EQ(received.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(received[i].index, i + 1);
    EXPECT_DOUBLE_EQ(received[i].time, (i + 1) / 24.0);
    EXPECT_EQ(received[i].stats_frame, i + 1);
    // The scene's own sinks wrote before it: preview, then the mesh export.
    const auto& st = received[i].stages;
    ASSERT_GE(st.size(), 2u);
    EXPECT_EQ(st[st.size() - 2], "preview");
    EXPECT_EQ(st.back(), "export");
  }
  // The stats log writes last, with the custom sink's seconds in every line of the range.
  std::ifstream in(dir.path() / "stats.jsonl");
  std::vector<int> frames;
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    frames.push_back(j["frame"].get<int>());
    EXPECT_EQ(j["seconds"]["recording"], 0.25) << line;
  }
  EXPECT_EQ(frames, (std::vector<int>{1, 2, 3}));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "preview" / "frame_0000.png"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "preview" / "frame_0003.png"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "preview" / "frame_0004.png"));
}


// A second water sphere with a start time joins S at the first frame at or after it, in a run
// and in a run resumed from a state saved before it: the same mesh.
TEST(Simulation, ABodyWithAStartTimeJoinsAtItsFrame) {
  auto j = testing::small_scene();
  j["time"]["frames"] = 4;
  j["bodies"].push_back({{"shape", "sphere"}, {"center", {0.5, 0.8, 0.5}}, {"radius", 0.08}, {"material", "water"},
                         {"start", 2.0 / 24}});
  const SceneDesc scene = parse_scene(j.dump(), "small.json", ".");
  Simulation sim(scene, build_initial_surfaces(scene), {.check = true});
  const double water0 = volume_of(sim.frame().stats, "water"), drop = 4.0 / 3.0 * std::numbers::pi * std::pow(0.08, 3);
  sim.step();
  EXPECT_NEAR(volume_of(sim.frame().stats, "water"), water0, 0.01 * water0) << "frame 1: not yet";
  BinaryWriter saved;
  sim.save_state(saved);
  sim.step();
  EXPECT_NEAR(volume_of(sim.frame().stats, "water"), water0 + drop, 0.05 * drop) << "frame 2: joined (a sphere 2.5 cells across, meshed at h)";
  sim.step();
  EXPECT_NEAR(volume_of(sim.frame().stats, "water"), water0 + drop, 0.05 * drop) << "frame 3: once";
  Simulation resumed(scene, build_initial_surfaces(scene));
  BinaryReader in(saved.bytes());
  resumed.load_state(in);
  resumed.step();
  resumed.step();
  EXPECT_EQ(resumed.frame().surfaces.materials[0].positions, sim.frame().surfaces.materials[0].positions);

  // An RLS body joins the RLS as a region.
  j["bodies"].back()["representation"] = "rls";
  const SceneDesc with_region = parse_scene(j.dump(), "small.json", ".");
  Simulation regions(with_region, build_initial_surfaces(with_region));
  regions.step();
  regions.step();
  const Frame two = regions.frame();  // frame() builds a Frame: hold it
  EXPECT_NEAR(volume_of(two.stats, "water"), water0 + drop, 0.05 * drop) << "frame 2: the region joined";
  const tracker::FrameSurfaces& joined = two.surfaces;
  ASSERT_GT(joined.rls_h, 0.0);
  EXPECT_LT(joined.rls_first_vertex[0], static_cast<int>(joined.materials[0].positions.size())) << "water from the RLS";
  const MaterialStats& water = two.stats.materials[0];
  const double sphere_area = 4 * std::numbers::pi * 0.08 * 0.08;
  EXPECT_NEAR(water.rls_area, sphere_area, 0.05 * sphere_area) << "stats.jsonl's rls_area: the region's surface";
  EXPECT_LT(water.rls_area, water.area);
  EXPECT_EQ(sim.frame().stats.materials[0].rls_area, 0.0);
}

}  // namespace
}  // namespace meniscus::pipeline
