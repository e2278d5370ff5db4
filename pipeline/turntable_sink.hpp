// Turntable sink: one frame's surfaces seen from a camera orbiting the look_at point, drawn by
// the preview or the path tracer to turntable/frame_NNNN.png (one image per orbit step).
#pragma once

#include <filesystem>

#include "pipeline/frame_sink.hpp"

namespace meniscus::pipeline {

class TurntableSink final : public FrameSink {
 public:
  /// Prepares out/turntable. `scene` must outlive the sink.
  TurntableSink(const SceneDesc& scene, const std::filesystem::path& out);
  /// Draws only the scene's turntable frame; other frames pass by untouched.
  void write(const Frame& frame, FrameStats& stats) override;

 private:
  const SceneDesc& scene_;
  std::filesystem::path dir_;
};

}  // namespace meniscus::pipeline
