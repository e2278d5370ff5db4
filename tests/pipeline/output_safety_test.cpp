// Output safety (issue 18): a run whose output folder disappears or fills up mid-run stops with
// one line naming the file and the reason, and what it had written stays whole: complete
// frames, the stats lines of finished frames, no temp files. The disk fills by RLIMIT_FSIZE
// (with SIGXFSZ ignored, write() fails with EFBIG), which needs no root and no real full disk.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/frame_sink.hpp"
#include "pipeline/mesh_io.hpp"
#include "pipeline/output_files.hpp"
#include "pipeline/run_scene.hpp"
#include "render/image.hpp"
#include "scene_test_util.hpp"
#include "tracker/mesh_validate.hpp"

namespace meniscus::pipeline {
namespace {

namespace fs = std::filesystem;

// Calls `act` when handed frame `at`, after the scene's own sinks and before the stats log.
class ActAtFrame final : public FrameSink {
 public:
  ActAtFrame(int at, std::function<void()> act) : at_(at), act_(std::move(act)) {}
  void write(const Frame& frame, FrameStats&) override {
    if (frame.index == at_) act_();
  }

 private:
  int at_;
  std::function<void()> act_;
};

// A file size limit for this process and no SIGXFSZ, both restored when it goes.
class FileSizeLimit {
 public:
  FileSizeLimit() {
    getrlimit(RLIMIT_FSIZE, &saved_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
  }
  void set(rlim_t bytes) {
    rlimit lim = saved_;
    lim.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &lim);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, old_handler_);
  }

 private:
  rlimit saved_{};
  void (*old_handler_)(int) = SIG_DFL;
};

SceneDesc scene_of(int frames) {
  auto j = testing::small_scene();
  j["time"]["frames"] = frames;
  return parse_scene(j.dump(), "small.json", ".");
}

// The message of the run's failure; "" if it ran through.
std::string run_failure(const SceneDesc& scene, const fs::path& out, FrameSinks extra) {
  try {
    run_scene(scene, {.output_dir = out, .quiet = true}, std::move(extra));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

FrameSinks act_at(int frame, std::function<void()> act) {
  FrameSinks sinks;
  sinks.push_back(std::make_unique<ActAtFrame>(frame, std::move(act)));
  return sinks;
}

std::vector<int> stats_frames(const fs::path& out) {
  std::vector<int> frames;
  std::ifstream in(out / "stats.jsonl");
  for (std::string line; std::getline(in, line);) frames.push_back(nlohmann::json::parse(line)["frame"].get<int>());
  return frames;
}

std::vector<std::string> temp_files(const fs::path& out) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(out, ec)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) found.push_back(e.path().string());
  }
  return found;
}

// Frames 0..last of preview and meshes decode whole: PNGs of the scene's size, closed meshes.
void expect_frames_whole(const fs::path& out, int last) {
  for (int f = 0; f <= last; ++f) {
    std::ifstream png(out / "preview" / frame_file_name("frame_", f, ".png"), std::ios::binary);
    const render::Image image = render::decode_png({std::istreambuf_iterator<char>(png), {}});
    EXPECT_EQ(image.width, 96) << "frame " << f;
    for (const char* material : {"water", "oil"}) {
      const auto mesh = load_mesh_file(out / "mesh" / frame_file_name(std::string(material) + "_", f, ".ply"), 2);
      EXPECT_EQ(tracker::validate(mesh).first_defect(), "") << material << " frame " << f;
    }
  }
}

TEST(OutputSafety, MeshFolderRemovedMidRunStopsWithOneLineAndKeepsTheRest) {
  testing::TempDir dir;
  const fs::path out = dir.path() / "out";
  const std::string failure = run_failure(scene_of(4), out, act_at(1, [&] { fs::remove_all(out / "mesh"); }));
  EXPECT_EQ(failure, (out / "mesh" / "water_0002.ply").string() + ": cannot write: No such file or directory");
  for (int f = 0; f <= 2; ++f) EXPECT_TRUE(fs::exists(out / "preview" / frame_file_name("frame_", f, ".png")));
  EXPECT_FALSE(fs::exists(out / "preview" / "frame_0003.png"));
  EXPECT_EQ(stats_frames(out), (std::vector<int>{0, 1}));  // frame 2 did not finish
  EXPECT_EQ(temp_files(out), std::vector<std::string>{});
}

TEST(OutputSafety, OutputFolderRemovedMidRunStopsWithOneLine) {
  testing::TempDir dir;
  const fs::path out = dir.path() / "out";
  const std::string failure = run_failure(scene_of(4), out, act_at(1, [&] { fs::remove_all(out); }));
  EXPECT_EQ(failure, (out / "stats.jsonl").string() + ": cannot write: No such file or directory");
  EXPECT_FALSE(fs::exists(out));  // nothing recreated behind the user's back
}

TEST(OutputSafety, FullDiskMidRunKeepsTheFinishedFramesWhole) {
  testing::TempDir dir;
  const fs::path out = dir.path() / "out";
  std::string failure;
  {
    FileSizeLimit limit;
    // From frame 2 on no file may pass 64 bytes: its stats log (two lines already) is the first
    // write to hit the limit.
    failure = run_failure(scene_of(4), out, act_at(2, [&] { limit.set(64); }));
  }
  EXPECT_EQ(failure, (out / "stats.jsonl").string() + ": cannot write: File too large");
  EXPECT_EQ(stats_frames(out), (std::vector<int>{0, 1}));
  expect_frames_whole(out, 2);
  EXPECT_FALSE(fs::exists(out / "preview" / "frame_0003.png"));
  EXPECT_EQ(temp_files(out), std::vector<std::string>{});
}

TEST(OutputSafety, FullDiskInTheCliIsOneErrorLineAndExitCode1) {
  testing::TempDir dir;
  auto j = testing::small_scene();
  j["time"]["frames"] = 6;
  j["output"]["preview"] = false;
  j["output"]["meshes"] = false;
  const auto scene = dir.write("s.json", j.dump());
  const fs::path out = dir.path() / "out";
  // 512 bytes a file for the run: stats.jsonl outgrows it within a few frames. The shell's
  // ignored SIGXFSZ stays ignored in meniscus.
  const std::string cmd = "trap '' XFSZ; ulimit -f 1; exec '" + std::string(MENISCUS_EXE) + "' run '" +
                          scene.string() + "' -q -o '" + out.string() + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string output;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) output.append(buf, n);
  const int status = pclose(p);
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 1) << output;
  EXPECT_EQ(output, "error: " + (out / "stats.jsonl").string() + ": cannot write: File too large\n");
  const std::vector<int> frames = stats_frames(out);
  EXPECT_GE(frames.size(), 1u);
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i], static_cast<int>(i));
  EXPECT_EQ(temp_files(out), std::vector<std::string>{});
}

}  // namespace
}  // namespace meniscus::pipeline
