// Mesh band refinement and the (m, d_S) node samples, with one triangle bin grid per material.
#include "tracker/mesh_distance.hpp"

#include <tbb/parallel_for.h>

#include <map>

#include "tracker/triangle_grid.hpp"

namespace meniscus::tracker {

std::vector<std::uint8_t> mesh_band_levels(const SurfaceMesh& mesh, const Srg& grid, double band_h,
                                           std::vector<std::uint8_t> levels) {
  if (levels.empty()) levels.assign(grid.cell_count(), 0);
  const double reach = band_h * grid.h();
  const auto& pos = mesh.positions();
  for (const Triangle& t : mesh.triangles()) {
    Aabb b;
    for (int v : t.v) b.extend(pos[v]);
    if (b.empty() || !std::isfinite(b.min.sum() + b.max.sum())) continue;
    const Ijk lo = grid.cell_of(b.min - Vec3::Constant(reach)), hi = grid.cell_of(b.max + Vec3::Constant(reach));
    for (int z = lo[2]; z <= hi[2]; ++z) {
      for (int y = lo[1]; y <= hi[1]; ++y) {
        for (int x = lo[0]; x <= hi[0]; ++x) {
          auto& l = levels[grid.cell_index({x, y, z})];
          l = std::max<std::uint8_t>(l, 1);
        }
      }
    }
  }
  return levels;
}

MaterialField material_field(const SurfaceMesh& mesh, const Srg& grid, const Voxelization& vox, double radius) {
  std::map<MaterialId, MaterialMesh> meshes;
  for (MaterialId m : mesh.materials()) meshes[m] = mesh.material_mesh(m);
  std::map<MaterialId, TriangleGrid> bins;
  for (const auto& [m, mm] : meshes) bins.emplace(m, TriangleGrid(mm.positions, mm.triangles, 2 * grid.h()));
  const MaterialMesh all = [&] {
    MaterialMesh a;
    for (const auto& [m, mm] : meshes) {
      const int base = static_cast<int>(a.positions.size());
      a.positions.insert(a.positions.end(), mm.positions.begin(), mm.positions.end());
      for (const auto& t : mm.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    }
    return a;
  }();
  const TriangleGrid any(all.positions, all.triangles, 2 * grid.h());
  MaterialField out;
  for (int l = 0; l < Srg::kLevels; ++l) {
    out[l].resize(grid.node_count(l));
    tbb::parallel_for(0, grid.node_count(l), [&](int i) {
      const NodeState& s = vox.states[l][i];
      const Vec3 p = grid.node_position(l, i);
      if (s.kind == NodeState::Kind::inside) {
        out[l][i] = {s.material, bins.at(s.material).distance(p, radius)};
      } else if (s.kind == NodeState::Kind::empty) {
        out[l][i] = {kAir, any.distance(p, radius)};
      } else {
        out[l][i] = {-1, any.distance(p, radius)};  // material estimation decides m
      }
    });
  }
  return out;
}

}  // namespace meniscus::tracker
