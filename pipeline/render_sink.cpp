// Path-traced frames through render::PathTracer (Embree). The tracer is built per frame: its
// BVH is of that frame's surfaces.
#include "pipeline/render_sink.hpp"

#include "base/stopwatch.hpp"
#include "pipeline/output_files.hpp"
#include "pipeline/render_bridge.hpp"
#include "render/image.hpp"
#include "render/path_tracer.hpp"

namespace meniscus::pipeline {

RenderSink::RenderSink(const SceneDesc& scene, const std::filesystem::path& out)
    : scene_(scene), dir_(prepare_output_folder(out / "render")) {}

void RenderSink::write(const Frame& frame, FrameStats& stats) {
  Stopwatch watch;
  const OutputDesc& o = scene_.output;
  const render::RenderScene rs = to_render_scene(scene_, frame.surfaces, *frame.solids);
  const render::PathTracer tracer(rs, o.render_options);
  const auto png = dir_ / frame_file_name("frame_", frame.index, ".png");
  const auto write_png = [&](const render::RadianceImage& image) {
    write_file_atomic(png, render::encode_png(render::tone_map(image, o.render_options.exposure)));
  };
  // Progressive: a watcher of the folder sees the frame sharpen; the last pass is the final image.
  const render::RadianceImage radiance =
      o.render_progressive ? tracer.render(rs.camera, [&](const render::RadianceImage& pass, int) { write_png(pass); })
                           : tracer.render();
  write_png(radiance);
  if (o.render_hdr) write_file_atomic(dir_ / frame_file_name("frame_", frame.index, ".hdr"), render::encode_hdr(radiance));
  stats.seconds.emplace_back("render", watch.lap());
}

}  // namespace meniscus::pipeline
