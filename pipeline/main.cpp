// meniscus: command-line entry point. Exit codes: 0 success, 2 bad input, 1 internal failure.
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <charconv>

#include "pipeline/contact_sheet.hpp"
#include "pipeline/initial_surfaces.hpp"
#include "pipeline/input_error.hpp"
#include "pipeline/memory_estimate.hpp"
#include "pipeline/render_cached.hpp"
#include "pipeline/render_farm.hpp"
#include "pipeline/run_scene.hpp"
#include "pipeline/scene_parse.hpp"
#include "pipeline/stop_request.hpp"
#include "pipeline/video.hpp"
#include "base/check.hpp"

namespace {

using namespace meniscus::pipeline;

constexpr const char* kVersion = "0.1.0";

void print_summary(const SceneDesc& s, const InitialSurfaces& init) {
  std::printf("scene %s: domain [%g %g %g]-[%g %g %g], resolution %d (h = %g)\n", s.name.c_str(),
              s.domain.min.x(), s.domain.min.y(), s.domain.min.z(), s.domain.max.x(),
              s.domain.max.y(), s.domain.max.z(), s.resolution, s.h());
  std::printf("  %zu materials:", s.materials.size());
  for (const auto& m : s.materials) {
    const char* kind = m.kind == MaterialKind::air ? "air" : m.kind == MaterialKind::solid ? "solid" : "liquid";
    std::printf(" %s (%s, id %d)", m.name.c_str(), kind, m.id);
  }
  std::printf("\n  %zu bodies: %d liquid mesh triangles, %d RLS regions, %zu solid meshes\n", s.bodies.size(),
              init.liquids.triangle_count(), init.rls ? init.rls->region_count() - 1 : 0, init.solids.size());
  std::printf("  %d frames at %g fps; grids need about %.1f MiB\n", s.time.frames, s.time.fps,
              (estimate_grid_bytes(s.domain, s.resolution) +
               (s.velocity.type == VelocityType::fluid
                    ? estimate_fluid_bytes(s.domain, s.fluid_resolution())
                    : 0)) /
                  1048576.0);
  for (const auto& w : init.warnings) std::printf("  warning: %s\n", w.c_str());
}

// "A-B" or "A". By hand rather than std::regex (whose matcher recurses once per character) and
// std::stoi (which throws past INT_MAX), so that any argument gets the usual one-line error.
bool parse_frame_range(const std::string& text, RunOptions& opt) {
  const char* end = text.data() + text.size();
  int first = 0, last = 0;
  auto [p, ec] = std::from_chars(text.data(), end, first);
  if (ec != std::errc() || p == text.data() || first < 0) return false;
  last = first;
  if (p != end && *p == '-') {
    const char* start = p + 1;
    const auto second = std::from_chars(start, end, last);
    if (second.ec != std::errc() || second.ptr == start || last < 0) return false;
    p = second.ptr;
  }
  if (p != end) return false;
  opt.first_frame = first;
  opt.last_frame = last;
  return true;
}

// "WxH", each 16..8192.
bool parse_image_size(const std::string& text, SceneOverrides& o) {
  const char* end = text.data() + text.size();
  int w = 0, h = 0;
  auto [p, ec] = std::from_chars(text.data(), end, w);
  if (ec != std::errc() || p == end || (*p != 'x' && *p != 'X')) return false;
  const auto second = std::from_chars(p + 1, end, h);
  if (second.ec != std::errc() || second.ptr != end || w < 16 || h < 16 || w > 8192 || h > 8192) return false;
  o.image_width = w, o.image_height = h;
  return true;
}

// What the command line gave, shared by the subcommands.
struct CliArgs {
  RunOptions run;
  std::string scene_path, frames, out_dir, image_size, progress = "text";
  int threads = 0;
  bool sheet = false, submit = false;
  SceneOverrides overrides;
  VideoOptions video;
  FarmOptions farm;
};

// --frames into `opt`; InputError with the usual one-line message.
void read_frame_range(const std::string& frames, RunOptions& opt) {
  if (frames.empty() || parse_frame_range(frames, opt)) return;
  const std::string shown = frames.size() <= 24 ? frames : frames.substr(0, 24) + "...";
  throw InputError("--frames " + shown + ": expected A-B or A, with frame numbers from 0");
}

std::filesystem::path output_folder(const SceneDesc& scene, const std::string& out_dir) {
  return out_dir.empty() ? std::filesystem::path("out") / scene.name : std::filesystem::path(out_dir);
}

int video_command(const CliArgs& a) {
  const SceneDesc scene = load_scene(a.scene_path);
  std::printf("wrote %s\n", make_video(scene, output_folder(scene, a.out_dir), a.video).c_str());
  return 0;
}

int farm_command(CliArgs a) {
  read_frame_range(a.frames, a.run);
  const SceneDesc scene = load_scene(a.scene_path);
  a.farm.scene_file = a.scene_path;
  a.farm.output_dir = output_folder(scene, a.out_dir);
  a.farm.first_frame = a.run.first_frame, a.farm.last_frame = a.run.last_frame;
  const FarmScripts scripts = write_farm_scripts(scene, a.farm, std::filesystem::read_symlink("/proc/self/exe"));
  std::printf("wrote %s (%d render tasks)\n", scripts.folder.c_str(), scripts.tasks);
  if (a.submit) std::printf("submitted jobs %s\n", submit_farm(scripts).c_str());
  return 0;
}

// `run` (simulate) or `render` (from the mesh cache), then the contact sheet.
int run_command(CliArgs a, bool from_cache) {
  RunOptions& opt = a.run;
  if (opt.quiet && opt.verbose) throw InputError("-q and -v: expected at most one of them");
  read_frame_range(a.frames, opt);
  std::unique_ptr<tbb::global_control> limit;
  if (a.threads > 0) {
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, a.threads);
  }
  if (!a.image_size.empty() && !parse_image_size(a.image_size, a.overrides)) {
    const std::string shown = a.image_size.size() <= 24 ? a.image_size : a.image_size.substr(0, 24) + "...";
    throw InputError("--image-size " + shown + ": expected WxH, e.g. 320x240, each 16..8192");
  }
  opt.output_dir = a.out_dir;
  opt.progress_json = a.progress == "json";
  const SceneDesc scene = load_scene(a.scene_path, a.overrides);
  install_stop_handlers();
  const RunResult r = from_cache ? render_from_cache(scene, opt) : run_scene(scene, opt);
  if (r.interrupted) {
    std::fprintf(stderr, "stopped after frame %d (%d frames written, each whole); %s\n", r.last_written, r.frames_written,
                 r.checkpoint.empty() ? "nothing to resume from yet"
                                      : ("checkpoint " + r.checkpoint.string() + "; --resume goes on from it").c_str());
    return 130;
  }
  if (a.sheet) {
    const int last = opt.last_frame < 0 ? scene.time.frames - 1 : opt.last_frame;
    const auto path = write_contact_sheet(r.output_dir, scene, opt.first_frame, last);
    if (!opt.quiet) std::printf("contact sheet: %s\n", path.c_str());
  }
  if (!opt.quiet) {
    std::string simulated;
    if (!from_cache) {
      simulated = " (simulated " + std::to_string(r.frames_simulated) + " frames, " + std::to_string(r.substeps) +
                  " substeps, from " + (r.resumed_from < 0 ? std::string("frame 0") : "the checkpoint of frame " + std::to_string(r.resumed_from)) + ")";
    }
    std::printf("%s %d frames to %s%s\n", from_cache ? "drew" : "wrote", r.frames_written, r.output_dir.c_str(),
                simulated.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "meniscus: multi-phase immiscible liquids, tracked with the semi-explicit surface tracker\n"
      "(explicit meshes + regional level sets), rendered to PNG frames and exported as meshes.\n"
      "Start with:  meniscus run scenes/default.json   (frames go to out/<scene-name>/)"};
  app.set_version_flag("--version", kVersion);
  app.require_subcommand(1);

  CliArgs a;
  auto* run = app.add_subcommand("run", "simulate a scene and write frames, meshes and stats");
  auto* render = app.add_subcommand("render", "draw a run's frames again from its meshes in mesh/ (no simulation)");
  for (auto* sub : {run, render}) {
    sub->add_option("SCENE", a.scene_path, "scene file (JSON, see scenes/SCHEMA.md)")->required();
    sub->add_option("-o,--output", a.out_dir, "output folder (default out/<scene-name>)");
    sub->add_option("--frames", a.frames, "frames to write, A-B inclusive or a single A (default all)");
    sub->add_option("--threads", a.threads, "worker threads (default: all cores)")->check(CLI::Range(1, 4096));
    sub->add_option("--resolution", a.overrides.resolution, "override the scene's resolution (a fluid grid it sets scales along)")
        ->check(CLI::Range(8, 8192));
    sub->add_option("--image-size", a.image_size, "override the image size, WxH (preview, render, turntable)");
    sub->add_flag("--sheet", a.sheet, "also write contact_sheet.png: the run's frames in one labelled grid");
    sub->add_flag("-q,--quiet", a.run.quiet, "no progress output");
    sub->add_option("--progress", a.progress, "progress on stderr: text (default) or json, one object per frame")
        ->check(CLI::IsMember({"text", "json"}));
  }
  run->add_flag("--check", a.run.check, "validate every mesh after each pass (slow)");
  run->add_flag("-v,--verbose", a.run.verbose, "print each frame's statistics");
  run->add_flag("--resume", a.run.resume,
                "go on from the newest checkpoint in checkpoint/ (frame 0 when there is none), so the same "
                "command can be rerun until the run is done");
  auto* video = app.add_subcommand("video", "assemble a run's frames into an H.264 mp4 with ffmpeg");
  video->add_option("SCENE", a.scene_path, "scene file")->required();
  video->add_option("-o,--output", a.out_dir, "the run's output folder (default out/<scene-name>)");
  video->add_option("--source", a.video.source, "preview (default), render or turntable")
      ->check(CLI::IsMember({"preview", "render", "turntable"}));
  video->add_option("--fps", a.video.fps, "frames per second (default: the scene's)")->check(CLI::Range(0.1, 1000.0));
  auto* farm = app.add_subcommand("farm", "write (and --submit) a Slurm array job that renders from the mesh cache");
  farm->add_option("SCENE", a.scene_path, "scene file")->required();
  farm->add_option("-o,--output", a.out_dir, "the run's output folder (default out/<scene-name>)");
  farm->add_option("--frames", a.frames, "frames to render, A-B or A (default all)");
  farm->add_option("--chunk", a.farm.chunk, "frames per array task (default 24)")->check(CLI::Range(1, 1000000));
  farm->add_flag("--simulate", a.farm.simulate, "also a first job that simulates the scene; the array waits for it");
  farm->add_option("--source", a.farm.video_source, "the video's frames: preview (default), render or turntable")
      ->check(CLI::IsMember({"preview", "render", "turntable"}));
  farm->add_flag("--submit", a.submit, "submit the jobs with sbatch and print their ids");
  std::string validate_path;
  auto* validate = app.add_subcommand("validate", "check a scene file and print a summary");
  validate->add_option("SCENE", validate_path, "scene file")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (*validate) {
      const SceneDesc scene = load_scene(validate_path);
      print_summary(scene, build_initial_surfaces(scene));
      return 0;
    }
    if (*video) return video_command(a);
    if (*farm) return farm_command(a);
    return run_command(a, render->parsed());
  } catch (const InputError& e) {
    for (const auto& line : e.messages()) std::fprintf(stderr, "error: %s\n", line.c_str());
    return 2;
  } catch (const meniscus::InvariantError& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
