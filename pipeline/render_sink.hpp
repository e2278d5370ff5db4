// Render sink: every frame path traced by Embree to render/frame_NNNN.png, optionally rewritten
// after each progressive pass, and optionally its linear radiance as render/frame_NNNN.hdr.
#pragma once

#include <filesystem>

#include "pipeline/frame_sink.hpp"

namespace meniscus::pipeline {

class RenderSink final : public FrameSink {
 public:
  /// Prepares out/render. `scene` must outlive the sink.
  RenderSink(const SceneDesc& scene, const std::filesystem::path& out);
  void write(const Frame& frame, FrameStats& stats) override;

 private:
  const SceneDesc& scene_;
  std::filesystem::path dir_;
};

}  // namespace meniscus::pipeline
