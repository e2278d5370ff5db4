// Mesh export sink: every frame's closed per-material meshes (S+ appended) as binary PLY,
// mesh/<material>_NNNN.ply, for external renderers.
#pragma once

#include <filesystem>

#include "pipeline/frame_sink.hpp"

namespace meniscus::pipeline {

class MeshExportSink final : public FrameSink {
 public:
  /// Prepares out/mesh. `scene` must outlive the sink (it names the materials).
  MeshExportSink(const SceneDesc& scene, const std::filesystem::path& out);
  void write(const Frame& frame, FrameStats& stats) override;

 private:
  const SceneDesc& scene_;
  std::filesystem::path dir_;
};

}  // namespace meniscus::pipeline
