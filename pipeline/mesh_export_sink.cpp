// PLY export of a frame's meshes (pipeline/mesh_io.*), one file per material, each written
// atomically, named by the scene's material names.
#include "pipeline/mesh_export_sink.hpp"

#include "base/stopwatch.hpp"
#include "pipeline/mesh_io.hpp"
#include "pipeline/output_files.hpp"
#include "pipeline/render_bridge.hpp"

namespace meniscus::pipeline {

MeshExportSink::MeshExportSink(const SceneDesc& scene, const std::filesystem::path& out)
    : scene_(scene), dir_(prepare_output_folder(out / "mesh")) {}

void MeshExportSink::write(const Frame& frame, FrameStats& stats) {
  Stopwatch watch;
  for (const auto& m : frame.surfaces.materials) {
    const std::string& name = scene_.materials[scene_material_of(scene_, m.material)].name;
    write_file_atomic(dir_ / frame_file_name(name + "_", frame.index, ".ply"), encode_ply(m));
  }
  stats.seconds.emplace_back("export", watch.lap());
}

}  // namespace meniscus::pipeline
