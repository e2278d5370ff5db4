// The exports of a frame, each file written atomically, named by the scene's material names.
#include "pipeline/mesh_export_sink.hpp"

#include <map>

#include <nlohmann/json.hpp>
#include <set>

#include "base/stopwatch.hpp"
#include "pipeline/export_interfaces.hpp"
#include "pipeline/export_mesh.hpp"
#include "pipeline/input_error.hpp"
#include "pipeline/gltf_writer.hpp"
#include "pipeline/output_files.hpp"
#include "pipeline/ply_writer.hpp"
#include "pipeline/vdb_writer.hpp"

namespace meniscus::pipeline {
namespace {

nlohmann::json vec_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// What an importer needs beyond the files: materials, camera, timing, the up axis.
std::string manifest(const SceneDesc& scene) {
  const ExportDesc& ex = scene.output.exports;
  nlohmann::json j;
  j["format"] = "meniscus-export";
  j["version"] = 1;
  j["scene"] = scene.name;
  j["fps"] = scene.time.fps;
  j["frames"] = scene.time.frames;
  j["up_axis"] = ex.up_axis == UpAxis::z ? "z" : "y";
  const char* modes[] = {"coincident", "overlap", "gap", "interfaces"};
  j["interface"] = modes[static_cast<int>(ex.interface)];
  j["offset"] = ex.interface == InterfaceMode::overlap || ex.interface == InterfaceMode::gap ? ex.offset * scene.h() : 0.0;
  j["files"] = {{"ply", scene.output.meshes}, {"glb", ex.glb}, {"vdb", ex.vdb}, {"solids", ex.solids}};
  for (const auto& m : scene.materials) {
    const char* kind = m.kind == MaterialKind::air ? "air" : m.kind == MaterialKind::solid ? "solid" : "liquid";
    j["materials"].push_back({{"name", m.name}, {"kind", kind}, {"color", vec_json(m.color)}, {"ior", m.ior},
                              {"surface", m.surface == render::SurfaceKind::diffuse ? "diffuse" : "dielectric"},
                              {"albedo", vec_json(m.albedo)}, {"attenuation_color", vec_json(m.attenuation_color)},
                              {"attenuation_distance", m.attenuation_distance}});
  }
  const auto& c = scene.camera;
  const auto& ro = scene.output.render_options;
  j["camera"] = {{"position", vec_json(to_up_axis(c.position.cast<double>(), ex.up_axis))},
                 {"look_at", vec_json(to_up_axis(c.look_at.cast<double>(), ex.up_axis))},
                 {"up", vec_json(to_up_axis(c.up.cast<double>(), ex.up_axis))},
                 {"fov_deg", c.fov_deg}, {"image_size", {ro.width, ro.height}}};
  const auto& e = scene.environment;
  j["environment"] = {{"light_direction", vec_json(to_up_axis(e.light_direction.cast<double>().normalized(), ex.up_axis))},
                      {"sky_zenith", vec_json(e.sky_zenith.cast<double>())},
                      {"sky_horizon", vec_json(e.sky_horizon.cast<double>())}};
  if (e.ground) {
    // The plane's height along the export's up axis (y-up: y = h; z-up: z = h).
    j["environment"]["ground"] = {{"height", e.ground_height}, {"albedo", vec_json(e.ground_albedo.cast<double>())}};
  }
  return j.dump(2) + "\n";
}

VdbOptions vdb_options(const SceneDesc& scene) {
  return {scene.output.exports.vdb_voxel * scene.h(), scene.output.exports.vdb_half_width, scene.output.exports.up_axis};
}

}  // namespace

bool exports_meshes(const SceneDesc& scene) {
  return scene.output.meshes || scene.output.exports.glb || scene.output.exports.vdb;
}

MeshExportSink::MeshExportSink(const SceneDesc& scene, const std::filesystem::path& out)
    : scene_(scene), dir_(prepare_output_folder(out / "mesh")) {
  std::vector<std::string> liquids, others;  // others: what a liquid's surface can face besides a liquid
  for (const auto& m : scene.materials) {
    if (m.kind == MaterialKind::air) air_name_ = m.name, air_ior_ = m.ior;
    if (m.kind == MaterialKind::liquid) liquids.push_back(m.name);
    if (m.kind == MaterialKind::solid) others.push_back(m.name);
  }
  others.push_back(air_name_);
  if (scene.output.exports.interface == InterfaceMode::interfaces) {
    prepare_output_folder(dir_ / "interfaces");
    std::set<std::string> names;
    std::vector<std::string> faced = liquids;
    faced.insert(faced.end(), others.begin(), others.end());
    for (size_t i = 0; i < liquids.size(); ++i) {
      for (size_t j = i + 1; j < faced.size(); ++j) {
        const std::string n = liquids[i] + "__" + faced[j];
        if (!names.insert(n).second) {
          throw InputError(scene.source.string() + ": /output/export/interface: two pairs of materials would share the file name '" +
                           n + "'; rename a material");
        }
      }
    }
  }
  write_file_atomic(dir_ / "scene.json", manifest(scene));
}

void MeshExportSink::write_solids(const Frame& frame) {
  solids_written_ = true;
  if (frame.solids) solids_ = export_solids(scene_, *frame.solids);
  if (!scene_.output.exports.solids) return;
  for (const auto& s : solids_) {
    if (scene_.output.meshes) write_file_atomic(dir_ / (s.name + ".ply"), encode_ply(s));
    if (scene_.output.exports.glb) write_file_atomic(dir_ / (s.name + ".glb"), encode_glb(scene_, {s}));
    if (scene_.output.exports.vdb) write_file_atomic(dir_ / (s.name + ".vdb"), encode_vdb({s}, vdb_options(scene_), nullptr, 0.0));
  }
}

// Each liquid's particles as mesh/<liquid>_particles_0000.ply; a file an earlier run left for a
// liquid that has none in this frame goes, so that the folder shows this run.
void MeshExportSink::write_particles(const Frame& frame) {
  std::map<tracker::MaterialId, std::vector<tracker::Particle>> by_material;
  for (const tracker::Particle& p : frame.surfaces.particles) by_material[p.material].push_back(p);
  for (const MaterialDesc& m : scene_.materials) {
    if (m.kind != MaterialKind::liquid) continue;
    const auto path = dir_ / frame_file_name(m.name + "_particles_", frame.index, ".ply");
    const auto it = by_material.find(m.id);
    if (it != by_material.end()) {
      write_file_atomic(path, encode_particle_ply(it->second, scene_.output.exports.up_axis));
    } else {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  }
}

void MeshExportSink::write(const Frame& frame, FrameStats& stats) {
  Stopwatch watch;
  if (!solids_written_) write_solids(frame);
  const ExportDesc& ex = scene_.output.exports;
  std::vector<ExportMesh> liquids = export_liquids(scene_, frame.surfaces, frame.velocity, frame.time);
  // A liquid surface within half a cell of a wall touches it.
  const double reach = 0.5 * scene_.h();
  if (ex.interface == InterfaceMode::overlap || ex.interface == InterfaceMode::gap) {
    const double d = (ex.interface == InterfaceMode::overlap ? 1 : -1) * ex.offset * scene_.h();
    apply_offsets(liquids, solids_, d, reach, scene_.h());
  }
  std::vector<InterfaceMesh> interfaces;
  if (ex.interface == InterfaceMode::interfaces) interfaces = interface_meshes(liquids, air_name_, solids_, reach);
  if (scene_.output.meshes) {
    for (const auto& m : liquids) write_file_atomic(dir_ / frame_file_name(m.name + "_", frame.index, ".ply"), encode_ply(m));
    write_particles(frame);
    for (const auto& i : interfaces) {
      const auto& in = scene_.materials[i.inside];
      const std::string out_name = i.outside < 0 ? air_name_ : scene_.materials[i.outside].name;
      const double out_ior = i.outside < 0 ? air_ior_ : scene_.materials[i.outside].ior;
      const std::vector<std::string> comments{"inside " + in.name + " " + std::to_string(in.ior),
                                              "outside " + out_name + " " + std::to_string(out_ior)};
      write_file_atomic(dir_ / "interfaces" / frame_file_name(i.mesh.name + "_", frame.index, ".ply"),
                        encode_ply(i.mesh, comments));
    }
  }
  if (ex.glb) {
    // Interfaces as extra nodes, each with a clear material of the IOR ratio inside / outside.
    std::vector<ExportMesh> meshes = liquids;
    std::vector<MaterialDesc> materials = scene_.materials;
    for (const auto& i : interfaces) {
      MaterialDesc d;
      d.name = i.mesh.name;
      d.ior = scene_.materials[i.inside].ior / (i.outside < 0 ? air_ior_ : scene_.materials[i.outside].ior);
      meshes.push_back(i.mesh);
      meshes.back().material = static_cast<int>(materials.size());
      materials.push_back(d);
    }
    write_file_atomic(dir_ / frame_file_name("frame_", frame.index, ".glb"), encode_glb(scene_, meshes, materials));
  }
  if (ex.vdb) {
    const tracker::VelocityField* u = ex.velocity ? frame.velocity : nullptr;
    write_file_atomic(dir_ / frame_file_name("frame_", frame.index, ".vdb"),
                      encode_vdb(liquids, vdb_options(scene_), u, frame.time));
  }
  stats.seconds.emplace_back("export", watch.lap());
}

}  // namespace meniscus::pipeline
