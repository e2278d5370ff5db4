// Frames rebuilt from the mesh cache and handed to the image sinks alone.
#include "pipeline/render_cached.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "pipeline/export_mesh.hpp"
#include "pipeline/frame_sink.hpp"
#include "pipeline/initial_surfaces.hpp"
#include "pipeline/input_error.hpp"
#include "pipeline/output_files.hpp"
#include "pipeline/ply_reader.hpp"
#include "pipeline/progress.hpp"
#include "pipeline/stop_request.hpp"

namespace meniscus::pipeline {
namespace fs = std::filesystem;
namespace {

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open");
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// The up axis the cached meshes were written in (mesh/scene.json; y when it is missing).
UpAxis cached_up_axis(const fs::path& mesh_dir) {
  const fs::path manifest = mesh_dir / "scene.json";
  if (!fs::exists(manifest)) return UpAxis::y;
  const auto j = nlohmann::json::parse(read_bytes(manifest), nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(manifest.string() + ": expected the JSON a run writes");
  return j.value("up_axis", std::string("y")) == "z" ? UpAxis::z : UpAxis::y;
}

// The liquid's particles of a frame, when the run left any (their velocities are not drawn).
void read_particles(const fs::path& file, tracker::MaterialId material, UpAxis up, std::vector<tracker::Particle>& out) {
  if (!fs::exists(file)) return;
  PlyMesh ply;
  try {
    ply = read_ply_points(read_bytes(file));
  } catch (const PlyError& e) {
    throw InputError(file.string() + ": " + e.what());
  }
  if (ply.radius.size() != ply.positions.size()) throw InputError(file.string() + ": expected a radius per particle");
  for (size_t i = 0; i < ply.positions.size(); ++i) {
    out.push_back({from_up_axis(ply.positions[i], up), Vec3::Zero(), ply.radius[i], material});
  }
}

}  // namespace

RunResult render_from_cache(const SceneDesc& scene, const RunOptions& opt) {
  RunResult result;
  result.output_dir = opt.output_dir.empty() ? fs::path("out") / scene.name : opt.output_dir;
  const fs::path mesh_dir = result.output_dir / "mesh";
  const int last = opt.last_frame < 0 ? scene.time.frames - 1 : opt.last_frame;
  if (opt.first_frame > last || last >= scene.time.frames) {
    throw InputError("--frames: the scene has frames 0.." + std::to_string(scene.time.frames - 1));
  }
  const UpAxis up = cached_up_axis(mesh_dir);
  const FrameSinks sinks = make_image_sinks(scene, result.output_dir);
  auto solids = std::make_shared<const std::vector<SolidMesh>>(build_initial_surfaces(scene).solids);
  Progress progress(last - opt.first_frame + 1, progress_style(opt));
  for (int f = opt.first_frame; f <= last; ++f) {
    Frame frame;
    frame.index = f;
    frame.time = f / scene.time.fps;
    frame.solids = solids;
    for (const auto& m : scene.materials) {
      if (m.kind != MaterialKind::liquid) continue;
      read_particles(mesh_dir / frame_file_name(m.name + "_particles_", f, ".ply"), m.id, up, frame.surfaces.particles);
      const fs::path file = mesh_dir / frame_file_name(m.name + "_", f, ".ply");
      if (!fs::exists(file)) continue;  // a liquid that had gone by this frame (or is all particles)
      PlyMesh ply;
      try {
        ply = read_ply(read_bytes(file));
      } catch (const PlyError& e) {
        throw InputError(file.string() + ": " + e.what());
      }
      tracker::MaterialMesh mesh;
      mesh.material = m.id;
      for (const auto& p : ply.positions) mesh.positions.push_back(from_up_axis(p, up));
      mesh.triangles = std::move(ply.triangles);
      frame.surfaces.materials.push_back(std::move(mesh));
    }
    if (frame.surfaces.materials.empty()) {
      throw InputError((mesh_dir / frame_file_name("<liquid>_", f, ".ply")).string() +
                       ": no liquid's mesh for this frame; run the scene first (meniscus run)");
    }
    std::sort(frame.surfaces.materials.begin(), frame.surfaces.materials.end(),
              [](const auto& a, const auto& b) { return a.material < b.material; });
    FrameStats stats;
    stats.frame = f;
    stats.time = frame.time;
    for (const auto& sink : sinks) sink->write(frame, stats);
    progress.update(++result.frames_written, f, stats.seconds);
    result.last_written = f;
    if (stop_requested() && f < last) {
      result.interrupted = true;
      break;
    }
  }
  progress.finish();
  return result;
}

}  // namespace meniscus::pipeline
