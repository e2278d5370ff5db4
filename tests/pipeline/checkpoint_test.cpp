// Checkpoints and resume end to end (issue "Long runs"): a run killed anywhere goes on from its
// last checkpoint and writes the same bytes as a run that was never stopped; --frames starts
// from a checkpoint; a checkpoint is used only by the simulation that wrote it.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <set>
#include <sstream>

#include "cli_util.hpp"
#include "pipeline/checkpoint.hpp"
#include "pipeline/ply_reader.hpp"
#include "pipeline/scene_parse.hpp"
#include "render/image.hpp"
#include "scene_test_util.hpp"

namespace meniscus::pipeline {
namespace {

namespace fs = std::filesystem;
using testing::file_bytes;
using testing::Result;
using testing::run;

// Oil rising through water in an open tank: the fluid solver, topology and quality passes, all
// of which a checkpoint must carry. 40 frames, a checkpoint every 5.
nlohmann::json fluid_scene() {
  return nlohmann::json::parse(R"({
    "name": "tank",
    "domain": {"min": [0, 0, 0], "max": [1, 1.25, 1]},
    "resolution": 24,
    "materials": [
      {"name": "water", "kind": "liquid", "density": 1000, "color": [0.15, 0.45, 0.95]},
      {"name": "oil", "kind": "liquid", "density": 900, "color": [0.95, 0.75, 0.15]}
    ],
    "bodies": [
      {"shape": "layer", "height": 1.0, "material": "water"},
      {"shape": "sphere", "center": [0.5, 0.3, 0.5], "radius": 0.18, "material": "oil"}
    ],
    "velocity": {"type": "fluid", "resolution": 12, "open_top": true, "volume_control": 0.5},
    "time": {"fps": 24, "frames": 40},
    "output": {"image_size": [64, 80], "checkpoint": {"every": 5}}
  })");
}

// Every file a run leaves under `out` is whole: previews decode, meshes parse, stats lines
// parse, each checkpoint's header reads. Temporary files of a killed writer are allowed.
void expect_whole(const fs::path& out) {
  if (!fs::exists(out)) return;  // killed before it made its output folder: nothing written
  int checkpoints = 0;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) continue;
    const std::string bytes = file_bytes(e.path());
    if (e.path().extension() == ".png") {
      EXPECT_NO_THROW(render::decode_png(std::vector<std::uint8_t>(bytes.begin(), bytes.end()))) << e.path();
    } else if (e.path().extension() == ".ply" && name.find("_particles_") != std::string::npos) {
      EXPECT_NO_THROW(read_ply_points(bytes)) << e.path();
    } else if (e.path().extension() == ".ply") {
      EXPECT_NO_THROW(read_ply(bytes)) << e.path();
    } else if (e.path().extension() == ".jsonl") {
      std::istringstream lines(bytes);
      for (std::string line; std::getline(lines, line);) {
        EXPECT_FALSE(nlohmann::json::parse(line, nullptr, false).is_discarded()) << e.path() << ": " << line;
      }
    } else if (e.path().extension() == ".bin") {
      ++checkpoints;
    }
  }
  EXPECT_EQ(static_cast<int>(list_checkpoints(out).size()), checkpoints) << "a checkpoint that does not read";
}

// The names and bytes of the files in out/<folder>.
std::map<std::string, std::string> folder_bytes(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(folder)) files[e.path().filename().string()] = file_bytes(e.path());
  return files;
}

// How many files in `folder` were written at or after `since`.
int written_since(const fs::path& folder, fs::file_time_type since) {
  std::error_code e;
  int n = 0;
  for (const auto& f : fs::directory_iterator(folder, e)) n += f.last_write_time(e) >= since;
  return n;
}

// N of "(simulated F frames, N substeps, ...", or -1.
long reported_substeps(const std::string& output) {
  const size_t at = output.find(" frames, ", output.find("(simulated "));
  return at == std::string::npos ? -1 : std::atol(output.c_str() + at + 9);
}

TEST(Checkpoint, KilledAnywhereAndResumedWritesTheSameBytesAsOneRun) {
  testing::TempDir dir;
  const auto scene = dir.write("tank.json", fluid_scene().dump());
  const auto start = std::chrono::steady_clock::now();
  const Result whole = run("run " + scene.string() + " -q -o " + (dir.path() / "whole").string());
  ASSERT_EQ(whole.code, 0) << whole.output;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // kill -9 20 times, each after the resumed run has written a random number of new previews
  // (0 to 6; a checkpoint every 5 frames, so some kills outlive one and the run goes on) and a
  // random part of a frame's time. Counting the run's own output, not the clock, keeps the kills
  // inside the run however loaded the machine is.
  const fs::path out = dir.path() / "killed";
  const double frame_seconds = seconds / fluid_scene()["time"]["frames"].get<int>();
  std::mt19937 rng(20261216);
  std::uniform_int_distribution<int> new_frames(0, 6);
  std::uniform_real_distribution<double> part_of_frame(0.0, 1.0);
  int killed_running = 0;
  for (int i = 0; i < 20; ++i) {
    const auto spawned = fs::file_time_type::clock::now();
    const pid_t pid = testing::spawn_meniscus({"run", scene.string(), "-q", "-o", out.string(), "--resume"});
    ASSERT_GT(pid, 0);
    const int wanted = new_frames(rng);
    int status = 0;
    bool exited = false;
    while (!(exited = waitpid(pid, &status, WNOHANG) == pid) && written_since(out / "preview", spawned) < wanted) {
      usleep(2000);
    }
    if (!exited) {
      usleep(static_cast<useconds_t>(part_of_frame(rng) * frame_seconds * 1e6));
      kill(pid, SIGKILL);
      ASSERT_EQ(waitpid(pid, &status, 0), pid);
    }
    if (WIFSIGNALED(status)) ++killed_running;
    expect_whole(out);
  }
  EXPECT_GE(killed_running, 10) << "most kills should land while the run is working";
  const Result done = run("run " + scene.string() + " -q -o " + out.string() + " --resume");
  ASSERT_EQ(done.code, 0) << done.output;
  expect_whole(out);
  for (const char* folder : {"mesh", "preview"}) {
    const auto a = folder_bytes(dir.path() / "whole" / folder), b = folder_bytes(out / folder);
    EXPECT_EQ(a.size(), b.size()) << folder;
    for (const auto& [name, bytes] : a) {
      const auto it = b.find(name);
      ASSERT_NE(it, b.end()) << folder << "/" << name << " missing after the kills";
      EXPECT_TRUE(it->second == bytes) << folder << "/" << name << " differs from the uninterrupted run";
    }
  }
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path() << " left behind";
  }
}

TEST(Checkpoint, FramesAfterACheckpointSimulateOnlyTheFramesSinceIt) {
  testing::TempDir dir;
  const auto scene = dir.write("tank.json", fluid_scene().dump());
  const std::string out = (dir.path() / "out").string();
  const Result first = run("run " + scene.string() + " -o " + out + " --frames 0-29");
  ASSERT_EQ(first.code, 0) << first.output;
  EXPECT_NE(first.output.find("from frame 0"), std::string::npos) << first.output;
  std::set<int> frames;
  for (const auto& c : list_checkpoints(out)) frames.insert(c.frame);
  EXPECT_EQ(frames, (std::set<int>{25, 29})) << "the last two are kept";

  const Result rest = run("run " + scene.string() + " -o " + out + " --frames 30-39");
  ASSERT_EQ(rest.code, 0) << rest.output;
  EXPECT_NE(rest.output.find("simulated 10 frames"), std::string::npos) << rest.output;
  EXPECT_NE(rest.output.find("from the checkpoint of frame 29"), std::string::npos) << rest.output;
  // The substeps it reports are those of the frames it wrote, and no more.
  long written = 0;
  std::ifstream stats(dir.path() / "out" / "stats.jsonl");
  for (std::string line; std::getline(stats, line);) {
    const auto j = nlohmann::json::parse(line);
    if (j["frame"].get<int>() >= 30) written += j["substeps"].get<long>();
  }
  EXPECT_GT(written, 0);
  EXPECT_EQ(reported_substeps(rest.output), written) << rest.output;

  // Done: --resume has nothing left; a camera change is not a simulation change.
  nlohmann::json moved = fluid_scene();
  moved["camera"] = {{"position", {0.5, 0.9, 3.0}}};
  const auto moved_file = dir.write("moved.json", moved.dump());
  const Result again = run("run " + moved_file.string() + " -o " + out + " --resume");
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("frames up to 39 are done"), std::string::npos) << again.output;

  // Another density is another simulation: --resume names the key and stops.
  nlohmann::json denser = fluid_scene();
  denser["materials"][1]["density"] = 950;
  const auto denser_file = dir.write("denser.json", denser.dump());
  const Result refused = run("run " + denser_file.string() + " -o " + out + " --resume");
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("/materials/1/density"), std::string::npos) << refused.output;
}

TEST(Checkpoint, DamagedCheckpointsAreErrorsAndKeepAllKeepsEveryOne) {
  testing::TempDir dir;
  nlohmann::json j = fluid_scene();
  j["time"]["frames"] = 12;
  j["output"]["checkpoint"] = {{"every", 2}, {"keep_all", true}};
  const auto scene = dir.write("tank.json", j.dump());
  const fs::path out = dir.path() / "out";
  ASSERT_EQ(run("run " + scene.string() + " -q -o " + out.string() + " --frames 0-8").code, 0);
  std::set<int> frames;
  for (const auto& c : list_checkpoints(out)) frames.insert(c.frame);
  EXPECT_EQ(frames, (std::set<int>{2, 4, 6, 8}));

  // One byte of the state changed: the checksum finds it. A truncated file: its length does.
  const fs::path newest = checkpoint_folder(out) / "checkpoint_0008.bin";
  std::string bytes = file_bytes(newest);
  bytes[bytes.size() / 2] ^= 0x40;
  std::ofstream(newest, std::ios::binary) << bytes;
  Result r = run("run " + scene.string() + " -q -o " + out.string() + " --resume");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("checkpoint_0008.bin: cannot resume from this checkpoint: checksum"), std::string::npos)
      << r.output;
  std::ofstream(newest, std::ios::binary) << bytes.substr(0, bytes.size() - 100);
  r = run("run " + scene.string() + " -q -o " + out.string() + " --resume");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
  // Without the damaged one, the one before it serves.
  fs::remove(newest);
  r = run("run " + scene.string() + " -o " + out.string() + " --resume");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("from the checkpoint of frame 6"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace meniscus::pipeline
