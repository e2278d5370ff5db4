// Replays the regression corpus (README.md beside this file): each scene that once broke a run
// runs clean with --check, each input that once broke parsing or loading is rejected with
// short located lines, exit code 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "pipeline/scene_parse.hpp"
#include "../pipeline/scene_test_util.hpp"

namespace meniscus::pipeline {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(MENISCUS_SOURCE_DIR) / "tests" / "regressions";

struct Case {
  std::string name;  // the file name without .json / .bad.json
  bool bad;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name << (c.bad ? ".bad.json" : ".json"); }

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const auto& entry : fs::directory_iterator(kDir)) {
    const std::string file = entry.path().filename().string();
    if (!file.ends_with(".json")) continue;
    const bool bad = file.ends_with(".bad.json");
    out.push_back({file.substr(0, file.size() - (bad ? 9 : 5)), bad});
  }
  std::sort(out.begin(), out.end(), [](const Case& a, const Case& b) { return a.name < b.name; });
  return out;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliResult {
  int code;
  std::string err;  // stderr only
};

// From the corpus folder, so that messages name the files as the README shows them.
CliResult run_in_corpus(const std::string& args) {
  const std::string cmd = "cd '" + kDir.string() + "' && '" + MENISCUS_EXE + "' " + args + " 2>&1 >/dev/null";
  CliResult r{-1, ""};
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) r.err.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// "fluid.max_speed <= 1e-3": the value at that dotted path of a stats line against a bound.
void check_limit(const nlohmann::json& stats, const std::string& limit) {
  std::istringstream in(limit);
  std::string path, op;
  double bound = 0;
  ASSERT_TRUE(in >> path >> op >> bound && (op == "<=" || op == ">=")) << "bad limit: " << limit;
  const nlohmann::json* v = &stats;
  for (size_t start = 0; start <= path.size();) {
    const size_t dot = std::min(path.find('.', start), path.size());
    const std::string key = path.substr(start, dot - start);
    ASSERT_TRUE(v->is_object() && v->contains(key)) << path << " not in the last stats line";
    v = &(*v)[key];
    start = dot + 1;
  }
  ASSERT_TRUE(v->is_number()) << path;
  const double x = v->get<double>();
  EXPECT_TRUE(op == "<=" ? x <= bound : x >= bound) << limit << ", got " << x;
}

class Regression : public ::testing::TestWithParam<Case> {};

TEST_P(Regression, Replays) {
  const Case& c = GetParam();
  if (c.bad) {
    const CliResult r = run_in_corpus("validate " + c.name + ".bad.json");
    EXPECT_EQ(r.code, 2) << r.err;
    const std::string expect = lines_of(read_text(kDir / (c.name + ".expect"))).at(0);
    const auto lines = lines_of(r.err);
    EXPECT_GE(lines.size(), 1u);
    EXPECT_LE(lines.size(), 20u) << r.err;
    for (const auto& line : lines) {
      EXPECT_TRUE(line.starts_with("error: ")) << line;
      EXPECT_LT(line.size(), 200u) << line;
    }
    EXPECT_TRUE(std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(expect) != l.npos; }))
        << "no line contains: " << expect << "\n" << r.err;
    return;
  }
  testing::TempDir out;
  const CliResult r = run_in_corpus("run " + c.name + ".json --check -q -o '" + out.path().string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto stats = lines_of(read_text(out.path() / "stats.jsonl"));
  ASSERT_EQ(static_cast<int>(stats.size()), load_scene(kDir / (c.name + ".json")).time.frames);
  const fs::path limits = kDir / (c.name + ".limits");
  if (!fs::exists(limits)) return;
  const auto last = nlohmann::json::parse(stats.back());
  for (const auto& limit : lines_of(read_text(limits))) {
    if (!limit.empty() && limit[0] != '#') check_limit(last, limit);
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, Regression, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string name = info.param.name + (info.param.bad ? "_bad" : "");
                           std::replace_if(name.begin(), name.end(), [](char ch) { return !std::isalnum(static_cast<unsigned char>(ch)); }, '_');
                           return name;
                         });

}  // namespace
}  // namespace meniscus::pipeline
