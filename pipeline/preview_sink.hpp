// Preview sink: every frame drawn by the OSMesa preview rasterizer to preview/frame_NNNN.png
// (DESIGN.md "one frame, as data").
#pragma once

#include <filesystem>

#include "pipeline/frame_sink.hpp"
#include "render/preview.hpp"

namespace meniscus::pipeline {

class PreviewSink final : public FrameSink {
 public:
  /// Prepares out/preview and creates the GL context. `scene` must outlive the sink.
  PreviewSink(const SceneDesc& scene, const std::filesystem::path& out);
  void write(const Frame& frame, FrameStats& stats) override;

 private:
  const SceneDesc& scene_;
  std::filesystem::path dir_;
  render::Preview preview_;
};

}  // namespace meniscus::pipeline
