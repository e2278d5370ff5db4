// Per-vertex attributes of the exported meshes and the up-axis turn.
#include "pipeline/export_mesh.hpp"

#include <map>

#include "pipeline/render_bridge.hpp"

namespace meniscus::pipeline {

std::vector<Vec3> vertex_normals(const std::vector<Vec3>& positions, const std::vector<std::array<int, 3>>& triangles) {
  std::vector<Vec3> n(positions.size(), Vec3::Zero());
  for (const auto& t : triangles) {
    // The cross product's length is twice the area: the sum weights each face by its area.
    const Vec3 c = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    for (int k = 0; k < 3; ++k) n[t[k]] += c;
  }
  for (auto& v : n) {
    const double len = v.norm();
    v = len > 0 ? Vec3(v / len) : Vec3::Zero();
  }
  return n;
}

namespace {

// Normals and velocities are taken in meniscus's frame, then everything is turned.
void finish(ExportMesh& e, const ExportDesc& ex, const tracker::VelocityField* u, double t) {
  if (ex.normals) e.normals = vertex_normals(e.positions, e.triangles);
  if (ex.velocity && u) {
    e.velocities.resize(e.positions.size());
    for (size_t i = 0; i < e.positions.size(); ++i) e.velocities[i] = u->at(e.positions[i], t);
  }
  for (auto* attr : {&e.positions, &e.normals, &e.velocities}) {
    for (auto& v : *attr) v = to_up_axis(v, ex.up_axis);
  }
}

}  // namespace

std::vector<ExportMesh> export_liquids(const SceneDesc& scene, const tracker::FrameSurfaces& surfaces,
                                       const tracker::VelocityField* u, double t) {
  std::vector<ExportMesh> out;
  for (size_t i = 0; i < surfaces.materials.size(); ++i) {
    const auto& m = surfaces.materials[i];
    ExportMesh e;
    if (surfaces.rls_h > 0 && i < surfaces.rls_first_vertex.size() &&
        surfaces.rls_first_vertex[i] < static_cast<int>(m.positions.size())) {
      e.rls_first_vertex = surfaces.rls_first_vertex[i];
      e.rls_origin = to_up_axis(surfaces.rls_origin, scene.output.exports.up_axis);
      e.rls_h = surfaces.rls_h;
    }
    e.material = scene_material_of(scene, m.material);
    e.name = scene.materials[e.material].name;
    e.positions = m.positions;
    e.triangles = m.triangles;
    finish(e, scene.output.exports, u, t);
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<ExportMesh> export_solids(const SceneDesc& scene, const std::vector<SolidMesh>& solids) {
  std::map<int, ExportMesh> by_material;
  for (const auto& s : solids) {
    ExportMesh& e = by_material[s.material];
    e.material = s.material;
    e.name = scene.materials[s.material].name;
    const int base = static_cast<int>(e.positions.size());
    e.positions.insert(e.positions.end(), s.mesh.positions.begin(), s.mesh.positions.end());
    for (const auto& tri : s.mesh.triangles) e.triangles.push_back({tri[0] + base, tri[1] + base, tri[2] + base});
  }
  std::vector<ExportMesh> out;
  for (auto& [material, e] : by_material) {
    finish(e, scene.output.exports, nullptr, 0.0);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace meniscus::pipeline
