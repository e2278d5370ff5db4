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

// Triangle bins per material and over all materials, for d_S queries. They index S's own
// positions: only the triangles' vertex triples are regrouped by material.
struct DistanceBins {
  std::map<MaterialId, std::vector<std::array<int, 3>>> triangles;
  std::map<MaterialId, TriangleGrid> bins;
  std::vector<std::array<int, 3>> all;
  std::optional<TriangleGrid> any;

  DistanceBins(const SurfaceView& mesh, double cell) {
    all.reserve(mesh.triangles.size());
    for (const Triangle& t : mesh.triangles) {
      triangles[t.material].push_back(t.v);
      all.push_back(t.v);
    }
    for (const auto& [m, tris] : triangles) bins.emplace(m, TriangleGrid(mesh.positions, tris, cell));
    any.emplace(mesh.positions, all, cell);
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
  if (distances) bins.emplace(mesh.view(), 2 * grid.h());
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

void fill_distances(MaterialField& field, const SurfaceView& mesh, const Srg& grid, const std::vector<int>& nodes,
                    double radius, int level) {
  if (nodes.empty() || mesh.triangles.empty()) return;
  const DistanceBins bins(mesh, 2 * grid.h());
  const int L = level;
  tbb::parallel_for(size_t(0), nodes.size(), [&](size_t k) {
    const int i = nodes[k];
    const Vec3 p = grid.node_position(L, i);
    auto it = bins.bins.find(field[L][i].code);
    field[L][i].d = static_cast<float>(it != bins.bins.end() ? it->second.distance(p, radius) : bins.any->distance(p, radius));
  });
}

}  // namespace meniscus::tracker
