// Mesh band refinement and the (m, d_S) node samples, with one triangle bin grid per material.
#include "tracker/mesh_distance.hpp"

#include <tbb/parallel_for.h>

#include <map>
#include <optional>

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
          l = std::max<std::uint8_t>(l, Srg::kMeshLevel);
        }
      }
    }
  }
  return levels;
}

namespace {

// Triangle bins per material and over all materials, for d_S queries.
struct DistanceBins {
  std::map<MaterialId, MaterialMesh> meshes;
  std::map<MaterialId, TriangleGrid> bins;
  MaterialMesh all;
  std::optional<TriangleGrid> any;

  DistanceBins(const SurfaceMesh& mesh, double cell) {
    for (MaterialId m : mesh.materials()) meshes[m] = mesh.material_mesh(m);
    for (const auto& [m, mm] : meshes) bins.emplace(m, TriangleGrid(mm.positions, mm.triangles, cell));
    for (const auto& [m, mm] : meshes) {
      const int base = static_cast<int>(all.positions.size());
      all.positions.insert(all.positions.end(), mm.positions.begin(), mm.positions.end());
      for (const auto& t : mm.triangles) all.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    }
    any.emplace(all.positions, all.triangles, cell);
  }
  // d_S for a node of state s at p: to its own material's mesh, or to the nearest mesh.
  double distance(const NodeState& s, const Vec3& p, double radius) const {
    if (s.kind == NodeState::Kind::inside) return bins.at(s.material).distance(p, radius);
    return any->distance(p, radius);
  }
};

}  // namespace

MaterialField material_field(const SurfaceMesh& mesh, const Srg& grid, const Voxelization& vox, double radius,
                             bool distances) {
  std::optional<DistanceBins> bins;
  if (distances) bins.emplace(mesh, 2 * grid.h());
  MaterialField out;
  for (int l = 0; l < Srg::kLevels; ++l) {
    out[l].resize(grid.node_count(l));
    tbb::parallel_for(0, grid.node_count(l), [&](int i) {
      const NodeState& s = vox.states[l][i];
      const double d = bins ? bins->distance(s, grid.node_position(l, i), radius) : radius;
      if (s.kind == NodeState::Kind::inside) {
        out[l][i] = {s.material, d};
      } else if (s.kind == NodeState::Kind::empty) {
        out[l][i] = {kAir, d};
      } else {
        out[l][i] = {-1, d};  // material estimation decides m
      }
    });
  }
  return out;
}

void fill_distances(MaterialField& field, const SurfaceMesh& mesh, const Srg& grid, const std::vector<int>& nodes,
                    double radius) {
  if (nodes.empty() || mesh.triangle_count() == 0) return;
  const DistanceBins bins(mesh, 2 * grid.h());
  constexpr int L = 1;
  tbb::parallel_for(size_t(0), nodes.size(), [&](size_t k) {
    const int i = nodes[k];
    const Vec3 p = grid.node_position(L, i);
    auto it = bins.bins.find(field[L][i].code);
    field[L][i].d = static_cast<float>(it != bins.bins.end() ? it->second.distance(p, radius) : bins.any->distance(p, radius));
  });
}

}  // namespace meniscus::tracker
