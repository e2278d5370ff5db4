// Atomic writes, output folder checks, frame names, and stats.jsonl merging.
#include <gtest/gtest.h>

#include <fstream>

#include "pipeline/frame_stats.hpp"
#include "pipeline/output_files.hpp"
#include "scene_test_util.hpp"

namespace meniscus::pipeline {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(OutputFiles, AtomicWriteReplacesAndLeavesNoTempFiles) {
  testing::TempDir dir;
  const auto p = dir.path() / "a.txt";
  write_file_atomic(p, std::string("first"));
  write_file_atomic(p, std::string("second"));
  EXPECT_EQ(slurp(p), "second");
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1);
}

TEST(OutputFiles, FailedWriteKeepsTheOldFile) {
  testing::TempDir dir;
  const auto p = dir.path() / "keep.txt";
  write_file_atomic(p, std::string("precious"));
  // A folder in the way of the rename target makes the write fail after the temp file.
  EXPECT_THROW(write_file_atomic(dir.path() / "missing_folder" / "x.txt", std::string("y")), std::runtime_error);
  std::filesystem::create_directory(dir.path() / "blocker");
  EXPECT_THROW(write_file_atomic(dir.path() / "blocker", std::string("y")), std::runtime_error);
  EXPECT_EQ(slurp(p), "precious");
  EXPECT_TRUE(std::filesystem::is_directory(dir.path() / "blocker"));
}

TEST(OutputFiles, UnwritableOutputFolderIsAnInputError) {
  testing::TempDir dir;
  const auto file = dir.write("plain_file", "x");
  try {
    prepare_output_folder(file / "sub");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plain_file/sub: cannot create output folder"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(prepare_output_folder(file), InputError);
  EXPECT_NO_THROW(prepare_output_folder(dir.path() / "new" / "nested"));
}

TEST(OutputFiles, FrameNamesArePaddedToFourDigits) {
  EXPECT_EQ(frame_file_name("frame_", 7, ".png"), "frame_0007.png");
  EXPECT_EQ(frame_file_name("oil_", 12345, ".ply"), "oil_12345.ply");
}

TEST(StatsLog, KeepsFramesThatThisRunDoesNotWrite) {
  testing::TempDir dir;
  const auto p = dir.path() / "stats.jsonl";
  {
    StatsLog log(p);
    for (int f = 0; f < 3; ++f) log.record({f, f / 24.0, 1, {{"water", 10, 0.5, 0.0, 0, 0.0, {}}}, {{"advect", 0.1}}, {}, {}, {}, {}, {}});
  }
  StatsLog again(p);
  again.record({1, 1 / 24.0, 2, {{"water", 12, 0.25, 0.0, 0, 0.0, {}}}, {}, {}, {}, {}, {}, {}});
  const std::string text = slurp(p);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
  std::istringstream lines(text);
  std::string l0, l1, l2;
  std::getline(lines, l0), std::getline(lines, l1), std::getline(lines, l2);
  EXPECT_EQ(nlohmann::json::parse(l0)["frame"], 0);
  EXPECT_EQ(nlohmann::json::parse(l1)["materials"]["water"]["triangles"], 12);
  EXPECT_EQ(nlohmann::json::parse(l2)["materials"]["water"]["volume"], 0.5);
  // The scene got shorter: the lines beyond its last frame go.
  StatsLog shorter(p, 2);
  shorter.record({0, 0.0, 1, {{"water", 9, 0.5, 0.0, 0, 0.0, {}}}, {}, {}, {}, {}, {}, {}});
  const std::string cut = slurp(p);
  EXPECT_EQ(std::count(cut.begin(), cut.end(), '\n'), 2) << cut;
}

}  // namespace
}  // namespace meniscus::pipeline
