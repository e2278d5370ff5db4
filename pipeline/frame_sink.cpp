// The sinks of a run, from the scene's "output" settings: the one place that knows which
// outputs exist and in which order they write.
#include "pipeline/frame_sink.hpp"

#include "pipeline/mesh_export_sink.hpp"
#include "pipeline/preview_sink.hpp"
#include "pipeline/render_sink.hpp"
#include "pipeline/stats_sink.hpp"
#include "pipeline/turntable_sink.hpp"

namespace meniscus::pipeline {

FrameSinks make_image_sinks(const SceneDesc& scene, const std::filesystem::path& out) {
  FrameSinks sinks;
  if (scene.output.preview) sinks.push_back(std::make_unique<PreviewSink>(scene, out));
  if (scene.output.render) sinks.push_back(std::make_unique<RenderSink>(scene, out));
  if (scene.output.turntable_frames > 0) sinks.push_back(std::make_unique<TurntableSink>(scene, out));
  return sinks;
}

FrameSinks make_sinks(const SceneDesc& scene, const std::filesystem::path& out, FrameSinks extra) {
  FrameSinks sinks = make_image_sinks(scene, out);
  if (exports_meshes(scene)) sinks.push_back(std::make_unique<MeshExportSink>(scene, out));
  for (auto& s : extra) sinks.push_back(std::move(s));
  sinks.push_back(std::make_unique<StatsSink>(out / "stats.jsonl", scene.time.frames));
  return sinks;
}

}  // namespace meniscus::pipeline
