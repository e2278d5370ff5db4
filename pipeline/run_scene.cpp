// Frame loop of `meniscus run` (DESIGN.md "one frame, as data").
#include "pipeline/run_scene.hpp"

#include <cmath>
#include <optional>

#include "pipeline/frame_stats.hpp"
#include "pipeline/initial_surfaces.hpp"
#include "pipeline/input_error.hpp"
#include "pipeline/mesh_io.hpp"
#include "pipeline/output_files.hpp"
#include "pipeline/progress.hpp"
#include "pipeline/render_bridge.hpp"
#include "pipeline/velocity_source.hpp"
#include "render/camera.hpp"
#include "render/path_tracer.hpp"
#include "render/preview.hpp"
#include "base/check.hpp"
#include "base/stopwatch.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/surface_tracker.hpp"

namespace meniscus::pipeline {
namespace fs = std::filesystem;

namespace {


void check_mesh(const tracker::SurfaceMesh& mesh, const std::string& when) {
  const auto report = tracker::validate(mesh);
  MENISCUS_CHECK(report.ok(), "--check after " + when + ": " + report.first_defect());
}

}  // namespace

RunResult run_scene(const SceneDesc& scene, const RunOptions& opt) {
  const int last_frame = opt.last_frame < 0 ? scene.time.frames - 1 : opt.last_frame;
  if (opt.first_frame < 0 || opt.first_frame > last_frame || last_frame >= scene.time.frames) {
    throw InputError("--frames " + std::to_string(opt.first_frame) + "-" + std::to_string(last_frame) +
                     ": expected a range inside 0-" + std::to_string(scene.time.frames - 1));
  }
  RunResult result;
  result.output_dir = opt.output_dir.empty() ? fs::path("out") / scene.name : opt.output_dir;
  const fs::path out = result.output_dir;
  prepare_output_folder(out);
  if (scene.output.preview) prepare_output_folder(out / "preview");
  if (scene.output.meshes) prepare_output_folder(out / "mesh");
  if (scene.output.render) prepare_output_folder(out / "render");
  if (scene.output.turntable_frames > 0) prepare_output_folder(out / "turntable");

  Progress progress(last_frame - opt.first_frame + 1, opt.quiet);
  InitialSurfaces init = build_initial_surfaces(scene);
  for (const auto& w : init.warnings) progress.message("warning: " + w);
  if (opt.check) check_mesh(init.liquids, "building the bodies");

  tracker::TrackerOptions tracker_options = scene.tracker.options;
  tracker_options.check = opt.check;  // the tracker validates after each of its topology passes
  tracker::SurfaceTracker tracker(std::move(init.liquids), std::move(init.rls), tracker_options);
  VelocitySource velocity(scene, init.solids);
  std::optional<render::Preview> preview;
  if (scene.output.preview) preview.emplace(scene.output.preview_options);
  StatsLog stats(out / "stats.jsonl", scene.time.frames);

  double t = 0.0;
  FrameAdvance advance;
  std::vector<std::pair<std::string, double>> topology;
  const double frame_dt = 1.0 / scene.time.fps;
  for (int frame = 0; frame <= last_frame; ++frame) {
    if (frame >= opt.first_frame) {
      Stopwatch watch;
      FrameStats st;
      st.frame = frame;
      st.time = t;
      st.substeps = advance.substeps;
      const tracker::FrameSurfaces surfaces = tracker.extract();
      for (const auto& m : surfaces.materials) {
        st.materials.push_back({scene.materials[scene_material_of(scene, m.material)].name,
                                static_cast<int>(m.triangles.size()),
                                tracker::enclosed_volume(m.positions, m.triangles)});
      }
      st.seconds = advance.seconds;
      st.fluid = advance.fluid;
      if (frame > 0 && scene.tracker.options.mesh_quality) {
        const tracker::MeshQualityStats& q = tracker.last_quality();
        st.quality = {{"splits", q.splits}, {"collapses", q.collapses}, {"flips", q.flips},
                      {"smoothed", q.smoothed}, {"pinches", q.pinches}, {"debris", q.debris}, {"rejected", q.rejected}};
      }
      st.topology = topology;
      watch.lap();
      const bool draws = preview || scene.output.render ||
                         (scene.output.turntable_frames > 0 && frame == scene.output.turntable_frame);
      const render::RenderScene rs = draws ? to_render_scene(scene, surfaces, init.solids) : render::RenderScene{};
      if (preview) {
        const auto image = preview->render(rs);
        write_file_atomic(out / "preview" / frame_file_name("frame_", frame, ".png"),
                          render::encode_png(image));
        st.seconds.emplace_back("preview", watch.lap());
      }
      if (scene.output.render) {
        const render::PathTracer tracer(rs, scene.output.render_options);
        const auto png = out / "render" / frame_file_name("frame_", frame, ".png");
        const float exposure = scene.output.render_options.exposure;
        const render::RadianceImage radiance =
            scene.output.render_progressive
                ? tracer.render(rs.camera, [&](const render::RadianceImage& pass, int) {
                    write_file_atomic(png, render::encode_png(render::tone_map(pass, exposure)));
                  })
                : tracer.render();
        write_file_atomic(png, render::encode_png(render::tone_map(radiance, exposure)));
        if (scene.output.render_hdr) {
          write_file_atomic(out / "render" / frame_file_name("frame_", frame, ".hdr"), render::encode_hdr(radiance));
        }
        st.seconds.emplace_back("render", watch.lap());
      }
      if (scene.output.turntable_frames > 0 && frame == scene.output.turntable_frame) {
        std::optional<render::PathTracer> tracer;
        if (scene.output.turntable_path_traced) tracer.emplace(rs, scene.output.render_options);
        if (!preview && !tracer) preview.emplace(scene.output.preview_options);
        for (int k = 0; k < scene.output.turntable_frames; ++k) {
          const render::Camera cam = render::orbit(scene.camera, 360.0f * k / scene.output.turntable_frames);
          const auto image = tracer ? render::tone_map(tracer->render(cam), scene.output.render_options.exposure)
                                    : preview->render(rs, cam);
          write_file_atomic(out / "turntable" / frame_file_name("frame_", k, ".png"), render::encode_png(image));
        }
        st.seconds.emplace_back("turntable", watch.lap());
      }
      if (scene.output.meshes) {
        for (const auto& m : surfaces.materials) {
          const std::string& name = scene.materials[scene_material_of(scene, m.material)].name;
          write_file_atomic(out / "mesh" / frame_file_name(name + "_", frame, ".ply"), encode_ply(m));
        }
        st.seconds.emplace_back("export", watch.lap());
      }
      stats.record(st);
      ++result.frames_written;
      progress.update(result.frames_written, frame);
      if (opt.verbose) progress.message(st.to_json_line());
    }
    if (frame == last_frame) break;
    // Advance one frame interval.
    advance = velocity.advance_frame(tracker, t, frame_dt);
    t = (frame + 1) * frame_dt;
    Stopwatch watch;
    if (scene.tracker.options.topology) {
      const tracker::TopologyStats ts = tracker.resolve_topology(&velocity.field(), t);
      advance.seconds.emplace_back("topology", watch.lap());
      const tracker::RemeshStats& rm = ts.remesh;
      topology = {{"voxelize_seconds", ts.voxelize_seconds}, {"estimate_seconds", ts.estimate_seconds},
                  {"cell_test_seconds", ts.cell_test_seconds}, {"remesh_seconds", ts.remesh_seconds},
                  {"cells_tested", ts.cells_tested}, {"complex_cells", ts.complex_cells},
                  {"regions", ts.regions}, {"invalid_nodes", ts.invalid_nodes}, {"thin_necks", ts.thin_necks},
                  {"distance_seconds", ts.distance_seconds}, {"skipped_regions", rm.skipped},
                  {"cells_remeshed", rm.cells}, {"fraction_remeshed", ts.fraction_remeshed()},
                  {"growth_rounds", rm.growth_rounds}, {"holes_filled", rm.holes_filled},
                  {"reverted", rm.reverted ? 1.0 : 0.0}};
    }
    tracker.improve_and_convert();
    advance.seconds.emplace_back("improve", watch.lap());
    if (opt.check) check_mesh(tracker.mesh(), "advection to frame " + std::to_string(frame + 1));
  }
  progress.finish();
  return result;
}

}  // namespace meniscus::pipeline
