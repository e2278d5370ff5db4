// ffmpeg runs as a child process with an argument vector (no shell, so no quoting of paths).
#include "pipeline/video.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <set>
#include <sstream>
#include <vector>

#include "pipeline/input_error.hpp"
#include "pipeline/output_files.hpp"

extern char** environ;

namespace meniscus::pipeline {
namespace fs = std::filesystem;
namespace {

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (!dir.empty() && access((fs::path(dir) / program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

int run_program(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

fs::path make_video(const SceneDesc& scene, const fs::path& out, const VideoOptions& o) {
  if (o.source != "preview" && o.source != "render" && o.source != "turntable") {
    throw InputError("--source " + o.source + ": expected preview, render or turntable");
  }
  const fs::path frames = out / o.source;
  std::set<int> found;  // frame numbers of frame_NNNN.png
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(frames, ec)) {
    const std::string n = e.path().filename().string();
    if (n.size() >= 14 && n.rfind("frame_", 0) == 0 && n.ends_with(".png") &&
        n.find_first_not_of("0123456789", 6) == n.size() - 4) {
      found.insert(std::stoi(n.substr(6, n.size() - 10)));
    }
  }
  if (found.empty()) throw InputError(frames.string() + ": no frame_NNNN.png to make a video of; run the scene first");
  const int first = *found.begin();
  for (int f = first; f <= *found.rbegin(); ++f) {
    if (!found.count(f)) {
      throw InputError((frames / frame_file_name("frame_", f, ".png")).string() +
                       ": missing, but later frames exist; a video needs frames without gaps (meniscus render --frames)");
    }
  }
  if (!on_path("ffmpeg")) throw InputError("ffmpeg: not found on PATH; install it (Debian: apt-get install ffmpeg)");
  const double fps = o.fps > 0 ? o.fps : o.source == "turntable" ? 24.0 : scene.time.fps;
  const fs::path target = out / (o.source + ".mp4");
  const fs::path temp = out / ("." + o.source + ".mp4.tmp-" + std::to_string(getpid()));
  const int rc = run_program({"ffmpeg", "-y", "-loglevel", "error", "-framerate", std::to_string(fps), "-start_number",
                              std::to_string(first), "-i", (frames / "frame_%04d.png").string(), "-c:v", "libx264",
                              "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-f", "mp4", temp.string()});
  if (rc != 0) {
    std::error_code ec;
    fs::remove(temp, ec);
    throw InputError(target.string() + ": ffmpeg failed (exit " + std::to_string(rc) + ")");
  }
  fs::rename(temp, target);
  return target;
}

}  // namespace meniscus::pipeline
