// Preview PNGs through render::Preview (OSMesa). The GL context lives as long as the sink, so
// it is made once per run rather than once per frame.
#include "pipeline/preview_sink.hpp"

#include "base/stopwatch.hpp"
#include "pipeline/output_files.hpp"
#include "pipeline/render_bridge.hpp"

namespace meniscus::pipeline {

PreviewSink::PreviewSink(const SceneDesc& scene, const std::filesystem::path& out)
    : scene_(scene), dir_(prepare_output_folder(out / "preview")), preview_(scene.output.preview_options) {}

void PreviewSink::write(const Frame& frame, FrameStats& stats) {
  Stopwatch watch;
  const render::Image image = preview_.render(to_render_scene(scene_, frame.surfaces, *frame.solids));
  write_file_atomic(dir_ / frame_file_name("frame_", frame.index, ".png"), render::encode_png(image));
  stats.seconds.emplace_back("preview", watch.lap());
}

}  // namespace meniscus::pipeline
