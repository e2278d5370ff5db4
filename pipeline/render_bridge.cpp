// Conversion of tracker meshes (double) to render meshes (float) with scene materials.
#include "pipeline/render_bridge.hpp"

#include <map>

#include "base/check.hpp"
#include "tracker/primitive_meshes.hpp"

namespace meniscus::pipeline {
namespace {

render::RenderMesh to_render_mesh(const tracker::MaterialMesh& m, int material) {
  render::RenderMesh r;
  r.material = material;
  r.positions.reserve(m.positions.size());
  for (const auto& p : m.positions) r.positions.push_back(p.cast<float>());
  r.triangles.reserve(m.triangles.size());
  for (const auto& t : m.triangles) {
    r.triangles.push_back({static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[1]),
                           static_cast<std::uint32_t>(t[2])});
  }
  return r;
}

// §7 particles as small spheres (80 triangles each), one closed mesh per material.
void add_particles(render::RenderScene& r, const SceneDesc& scene, const std::vector<tracker::Particle>& particles) {
  if (particles.empty()) return;
  static const tracker::SurfaceMesh unit = tracker::make_icosphere(Vec3::Zero(), 1.0, 0.6, tracker::kFirstLiquid);
  std::map<tracker::MaterialId, render::RenderMesh> by_material;
  for (const tracker::Particle& p : particles) {
    render::RenderMesh& m = by_material[p.material];
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    for (const Vec3& x : unit.positions()) m.positions.push_back((p.position + p.radius * x).cast<float>());
    for (const tracker::Triangle& t : unit.triangles()) {
      m.triangles.push_back({base + static_cast<std::uint32_t>(t.v[0]), base + static_cast<std::uint32_t>(t.v[1]),
                             base + static_cast<std::uint32_t>(t.v[2])});
    }
  }
  for (auto& [material, mesh] : by_material) {
    mesh.material = scene_material_of(scene, material);
    r.meshes.push_back(std::move(mesh));
  }
}

}  // namespace

int scene_material_of(const SceneDesc& scene, tracker::MaterialId id) {
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    if (scene.materials[i].id == id && scene.materials[i].kind != MaterialKind::solid) {
      return static_cast<int>(i);
    }
  }
  MENISCUS_CHECK(false, "no scene material has tracker id " + std::to_string(id));
}

render::RenderScene to_render_scene(const SceneDesc& scene, const tracker::FrameSurfaces& frame,
                                    const std::vector<SolidMesh>& solids) {
  render::RenderScene r;
  for (const auto& m : scene.materials) {
    render::RenderMaterial rm;
    rm.name = m.name;
    rm.color = m.color.cast<float>();
    rm.ior = static_cast<float>(m.ior);
    rm.opacity = static_cast<float>(m.opacity);
    rm.kind = m.surface;
    rm.albedo = m.albedo.cast<float>();
    rm.attenuation_color = m.attenuation_color.cast<float>();
    rm.attenuation_distance = m.attenuation_distance > 0 ? static_cast<float>(m.attenuation_distance)
                                                         : std::numeric_limits<float>::infinity();
    rm.priority = m.priority;
    r.materials.push_back(rm);
  }
  for (const auto& s : solids) r.meshes.push_back(to_render_mesh(s.mesh, s.material));
  for (const auto& m : frame.materials) {
    r.meshes.push_back(to_render_mesh(m, scene_material_of(scene, m.material)));
  }
  add_particles(r, scene, frame.particles);
  r.camera = scene.camera;
  r.environment = scene.environment;
  return r;
}

}  // namespace meniscus::pipeline
