// Running the meniscus executable from tests: a command's exit code and output, a process
// started in the background (to stop or kill it), a file's bytes.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern char** environ;

namespace meniscus::pipeline::testing {

struct Result {
  int code;
  std::string output;  // stdout and stderr together
};

/// A shell command's exit code and output (stderr included).
inline Result shell(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  Result r{-1, ""};
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// meniscus with these arguments (a shell word list).
inline Result run(const std::string& args) { return shell(std::string(MENISCUS_EXE) + " " + args); }

/// meniscus started in the background with these arguments, its output discarded; 0 on failure.
inline pid_t spawn_meniscus(std::vector<std::string> args) {
  args.insert(args.begin(), MENISCUS_EXE);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t quiet;
  posix_spawn_file_actions_init(&quiet);
  posix_spawn_file_actions_addopen(&quiet, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&quiet, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int e = posix_spawn(&pid, argv[0], &quiet, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&quiet);
  return e == 0 ? pid : 0;
}

inline std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

}  // namespace meniscus::pipeline::testing
