// Turntables with the preview or the path tracer. The renderer is made for the one frame that
// needs it, not held for the whole run.
#include "pipeline/turntable_sink.hpp"

#include <optional>

#include "base/stopwatch.hpp"
#include "pipeline/output_files.hpp"
#include "pipeline/render_bridge.hpp"
#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/path_tracer.hpp"
#include "render/preview.hpp"

namespace meniscus::pipeline {

TurntableSink::TurntableSink(const SceneDesc& scene, const std::filesystem::path& out)
    : scene_(scene), dir_(prepare_output_folder(out / "turntable")) {}

void TurntableSink::write(const Frame& frame, FrameStats& stats) {
  const OutputDesc& o = scene_.output;
  if (frame.index != o.turntable_frame) return;
  Stopwatch watch;
  const render::RenderScene rs = to_render_scene(scene_, frame.surfaces, *frame.solids);
  std::optional<render::PathTracer> tracer;
  std::optional<render::Preview> preview;
  if (o.turntable_path_traced) {
    tracer.emplace(rs, o.render_options);
  } else {
    preview.emplace(o.preview_options);
  }
  for (int k = 0; k < o.turntable_frames; ++k) {
    const render::Camera cam = render::orbit(scene_.camera, 360.0f * k / o.turntable_frames);
    const render::Image image =
        tracer ? render::tone_map(tracer->render(cam), o.render_options.exposure) : preview->render(rs, cam);
    write_file_atomic(dir_ / frame_file_name("frame_", k, ".png"), render::encode_png(image));
  }
  stats.seconds.emplace_back("turntable", watch.lap());
}

}  // namespace meniscus::pipeline
