// Mesh export sink: every frame's closed per-material meshes (S+ appended) for external
// renderers, as the scene's "output" asks: binary PLY per liquid (mesh/<material>_NNNN.ply,
// with normals and velocity), a .glb and a .vdb per frame (mesh/frame_NNNN.*), the solid
// bodies once per run (mesh/<solid>.*), the contacts offset or written once per pair of media
// (mesh/interfaces/<inside>__<outside>_NNNN.ply), and mesh/scene.json, which tells importers
// (the Blender script) what the files hold.
#pragma once

#include <filesystem>

#include "pipeline/export_mesh.hpp"
#include "pipeline/frame_sink.hpp"

namespace meniscus::pipeline {

class MeshExportSink final : public FrameSink {
 public:
  /// Prepares out/mesh and writes its scene.json. `scene` must outlive the sink. InputError
  /// when two pairs of media would share an interface file name.
  MeshExportSink(const SceneDesc& scene, const std::filesystem::path& out);
  void write(const Frame& frame, FrameStats& stats) override;

 private:
  void write_solids(const Frame& frame);
  void write_particles(const Frame& frame);

  const SceneDesc& scene_;
  std::filesystem::path dir_;
  std::string air_name_ = "air";
  double air_ior_ = 1.0;
  bool solids_written_ = false;
  std::vector<ExportMesh> solids_;  // the offsets and interfaces measure contacts against them
};

/// Whether the scene writes anything into mesh/ (PLY, glTF or VDB).
bool exports_meshes(const SceneDesc& scene);

}  // namespace meniscus::pipeline
