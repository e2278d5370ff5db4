// One distance per material from the first-order change dV = d * (free area), applied twice
// (the second time for what the curvature of the surface adds).
#include "tracker/volume_restoration.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "tracker/contact_twins.hpp"
#include "tracker/volume_ledger.hpp"

namespace meniscus::tracker {

std::map<MaterialId, double> restore_volumes(SurfaceMesh& mesh, const std::map<MaterialId, double>& target,
                                             double max_offset,
                                             const std::function<double(const Vec3&)>& solid_distance) {
  std::map<MaterialId, double> moved;
  if (mesh.triangle_count() == 0 || target.empty()) return moved;
  const ContactTwins twins(mesh.positions(), mesh.vertex_materials());
  std::vector<char> free(mesh.vertex_count(), 0);
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    free[v] = twins.of(v) == ContactTwins::kNone &&
              (!solid_distance || solid_distance(mesh.positions()[v]) > max_offset);
  }
  for (int round = 0; round < 2; ++round) {
    const auto& p = mesh.positions();
    // Area-weighted normals (the cross products' sum: |n| is twice the one-ring area) and
    // each material's free area, a third of every triangle's per free corner.
    std::vector<Vec3> normal(mesh.vertex_count(), Vec3::Zero());
    std::map<MaterialId, double> area;
    for (const Triangle& t : mesh.triangles()) {
      const Vec3 n = (p[t.v[1]] - p[t.v[0]]).cross(p[t.v[2]] - p[t.v[0]]);
      for (int v : t.v) {
        normal[v] += n;
        if (free[v]) area[t.material] += n.norm() / 6.0;
      }
    }
    const std::map<MaterialId, double> volumes = material_volumes(mesh);
    std::map<MaterialId, double> step;
    for (const auto& [m, v] : volumes) {
      const auto it = target.find(m);
      const auto a = area.find(m);
      if (it == target.end() || a == area.end() || !(a->second > 0)) continue;
      const double left = max_offset - std::abs(moved[m]);
      step[m] = std::clamp((it->second - v) / a->second, -left, left);
    }
    auto positions = mesh.mutable_positions();
    const auto& materials = mesh.vertex_materials();
    for (int v = 0; v < mesh.vertex_count(); ++v) {
      const auto it = step.find(materials[v]);
      if (!free[v] || it == step.end() || !(normal[v].norm() > 0)) continue;
      positions[v] += it->second * normal[v].normalized();
    }
    for (const auto& [m, d] : step) moved[m] += d;
  }
  return moved;
}

}  // namespace meniscus::tracker
