// A grid of spacing h/2 refined only within two h of S, voxelized, and a distance query at
// each overlapping node.
#include "tracker/mesh_overlap.hpp"

#include <cmath>

#include "tracker/mesh_distance.hpp"
#include "tracker/srg.hpp"
#include "tracker/triangle_grid.hpp"
#include "tracker/voxelize.hpp"

namespace meniscus::tracker {

MeshOverlap measure_overlap(const SurfaceMesh& mesh, const Aabb& domain, double h, double depth) {
  MeshOverlap o;
  if (mesh.triangle_count() == 0) return o;
  Srg g(domain, h / 2);
  std::vector<std::uint8_t> levels = mesh_band_levels(mesh, g, 2.0, {});
  for (auto& l : levels) l = l ? Srg::kFinest : 0;  // sample at h/2 near S only
  g.refine(levels);
  const Voxelization vox = voxelize(mesh, g);
  const std::vector<std::array<int, 3>> tris = triangle_corners(mesh);
  const TriangleGrid bins(mesh.positions(), tris, h);
  for (int i = 0; i < g.node_count(Srg::kFinest); ++i) {
    if (vox.states[Srg::kFinest][i].kind != NodeState::Kind::intra_intersecting) continue;
    ++o.nodes;
    if (bins.distance(g.node_position(Srg::kFinest, i), depth) >= depth) ++o.deep;
  }
  o.volume = o.nodes * std::pow(h / 2, 3);
  return o;
}

}  // namespace meniscus::tracker
