// The scripts quote every path for the shell; sbatch runs as a child with its output read back.
#include "pipeline/render_farm.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <memory>

#include "pipeline/input_error.hpp"
#include "pipeline/output_files.hpp"

namespace meniscus::pipeline {
namespace fs = std::filesystem;
namespace {

std::string quoted(const fs::path& p) {
  std::string s = "'";
  for (char c : p.string()) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

void write_script(const fs::path& path, const std::string& text) {
  write_file_atomic(path, text);
  chmod(path.c_str(), 0755);
}

// The #SBATCH lines; sbatch reads them only before the first command.
std::string header(const std::string& name, const fs::path& logs) {
  return "#!/bin/bash\n# Written by meniscus farm; submit with sbatch (or meniscus farm --submit).\n"
         "#SBATCH --job-name=" + name + "\n#SBATCH --output=" + (logs / (name + "_%A_%a.log")).string() + "\n"
         "#SBATCH --nodes=1\n#SBATCH --ntasks=1\n";
}

// sbatch's output (the job id with --parsable), or InputError.
std::string sbatch(const std::string& args) {
  const std::string cmd = "sbatch --parsable " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  if (!p) throw InputError("sbatch: cannot run it");
  std::string out;
  char buf[512];
  while (size_t n = fread(buf, 1, sizeof buf, p.get())) out.append(buf, n);
  const int status = pclose(p.release());
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  if (status != 0) {
    if (out.find("not found") != std::string::npos) throw InputError("sbatch: not found; install Slurm's client (Debian: slurm-client)");
    throw InputError("sbatch " + args + ": " + out);
  }
  return out.substr(0, out.find(';'));  // "id;cluster" on federated clusters
}

}  // namespace

FarmScripts write_farm_scripts(const SceneDesc& scene, const FarmOptions& o, const fs::path& exe) {
  const int last = o.last_frame < 0 ? scene.time.frames - 1 : o.last_frame;
  if (o.first_frame > last || last >= scene.time.frames) {
    throw InputError("--frames: expected a range within the scene's frames 0.." + std::to_string(scene.time.frames - 1));
  }
  if (o.chunk < 1) throw InputError("--chunk " + std::to_string(o.chunk) + ": expected at least 1 frame per task");
  const fs::path out = fs::absolute(o.output_dir), scene_file = fs::absolute(o.scene_file);
  FarmScripts s;
  s.folder = prepare_output_folder(out / "farm");
  s.tasks = (last - o.first_frame) / o.chunk + 1;
  const std::string me = quoted(fs::absolute(exe)), sc = quoted(scene_file), od = quoted(out);
  if (o.simulate) {
    s.simulate = s.folder / "simulate.sbatch";
    write_script(s.simulate, header("meniscus_simulate", s.folder) + "#SBATCH --exclusive\nset -euo pipefail\n# The whole simulation, one sequential job.\n" + me +
                                 " run " + sc + " -o " + od + " --frames " + std::to_string(o.first_frame) + "-" +
                                 std::to_string(last) + " --progress json\n");
  }
  s.render = s.folder / "render.sbatch";
  write_script(s.render, header("meniscus_render", s.folder) + "#SBATCH --array=0-" + std::to_string(s.tasks - 1) +
                             "\nset -euo pipefail\n# Task k renders frames first + k * chunk ... (chunk frames, the range's end at most).\n"
                             "first=" + std::to_string(o.first_frame) + " last=" + std::to_string(last) +
                             " chunk=" + std::to_string(o.chunk) + "\n"
                             "a=$((first + SLURM_ARRAY_TASK_ID * chunk))\nb=$((a + chunk - 1))\n"
                             "if ((b > last)); then b=$last; fi\n" +
                             me + " render " + sc + " -o " + od + " --frames \"$a-$b\" --threads \"${SLURM_CPUS_PER_TASK:-1}\" --progress json\n");
  s.video = s.folder / "video.sbatch";
  write_script(s.video, header("meniscus_video", s.folder) + "set -euo pipefail\n" + me + " video " + sc + " -o " + od + " --source " +
                            o.video_source + "\n");
  return s;
}

std::string submit_farm(const FarmScripts& s) {
  std::string ids, after;
  if (!s.simulate.empty()) {
    const std::string id = sbatch(quoted(s.simulate));
    ids = id + " ";
    after = "--dependency=afterok:" + id + " ";
  }
  const std::string render = sbatch(after + quoted(s.render));
  const std::string video = sbatch("--dependency=afterok:" + render + " " + quoted(s.video));
  return ids + render + " " + video;
}

}  // namespace meniscus::pipeline
