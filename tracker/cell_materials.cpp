// Cell materials for the fluid solver: voxelization on the cell-centre lattice, then RLS
// regions on top, then interface crossings per neighbouring pair of cells.
#include "tracker/cell_materials.hpp"

#include <tbb/parallel_for.h>

#include "base/check.hpp"
#include "tracker/voxelize.hpp"

namespace meniscus::tracker {
namespace {

Srg scanning_grid(const CellGrid& g) {
  MENISCUS_CHECK(g.dx > 0 && g.n[0] > 1 && g.n[1] > 1 && g.n[2] > 1, "cell grid needs 2+ cells per axis");
  Aabb box;
  box.extend(g.first_center);
  box.extend(g.center(g.n[0] - 1, g.n[1] - 1, g.n[2] - 1));
  Srg srg(box, g.dx);
  srg.refine(std::vector<std::uint8_t>(srg.cell_count(), Srg::kFinest));
  return srg;
}

}  // namespace

CellMaterialSampler::CellMaterialSampler(const CellGrid& grid) : grid_(grid), scan_(scanning_grid(grid)) {}

CellMaterials CellMaterialSampler::sample(const SurfaceMesh& mesh, const std::optional<RegionalLevelSet>& rls) const {
  const CellGrid& g = grid_;
  CellMaterials out;
  out.grid = g;
  out.material.assign(g.count(), kAir);
  for (auto& c : out.crossing) c.assign(g.count(), -1.0f);

  // Mesh: node states and crossings of the finest level, whose node (i, j, k) is cell (i, j, k).
  constexpr int L = Srg::kFinest;
  std::vector<int> node_of_cell(g.count(), -1);
  const Voxelization vox = voxelize(mesh, scan_, L);  // only the cell-centre lattice
  for (int idx = 0; idx < scan_.node_count(L); ++idx) {
    const Ijk c = scan_.node_coord(L, idx);
    if (c[0] >= g.n[0] || c[1] >= g.n[1] || c[2] >= g.n[2]) continue;
    const int cell = g.index(c[0], c[1], c[2]);
    node_of_cell[cell] = idx;
    const NodeState& s = vox.states[L][idx];
    // Self- or intra-intersecting nodes (tangles the topology pass has not yet resolved) take
    // the state queue's material: the fluid needs a density, not a verdict.
    if (s.kind != NodeState::Kind::empty) out.material[cell] = s.material;
  }

  // RLS regions decide inside themselves (M_R of §3.3); d is the distance to their interface.
  std::vector<float> rls_distance;
  std::vector<int> rls_code;
  const bool has_rls = rls && rls->region_count() > 1;
  if (has_rls) {
    rls_distance.assign(g.count(), 0.0f);
    rls_code.assign(g.count(), 0);
    tbb::parallel_for(0, g.n[2], [&](int k) {
      for (int j = 0; j < g.n[1]; ++j) {
        for (int i = 0; i < g.n[0]; ++i) {
          const int cell = g.index(i, j, k);
          const RlsValue v = rls->sample(g.center(i, j, k));
          rls_code[cell] = v.code;
          rls_distance[cell] = v.d;
          if (v.code != 0) out.material[cell] = rls->region(v.code).material;
        }
      }
    });
  }

  tbb::parallel_for(0, g.n[2], [&](int k) {
    for (int j = 0; j < g.n[1]; ++j) {
      for (int i = 0; i < g.n[0]; ++i) {
        const int cell = g.index(i, j, k);
        const Ijk c{i, j, k};
        for (int a = 0; a < 3; ++a) {
          if (c[a] + 1 >= g.n[a]) continue;
          Ijk nb = c;
          ++nb[a];
          const int other = g.index(nb[0], nb[1], nb[2]);
          if (out.material[cell] == out.material[other]) continue;
          float t = 0.5f;
          if (has_rls && rls_code[cell] != rls_code[other]) {
            const float da = rls_distance[cell], db = rls_distance[other];
            if (da + db > 0) t = da / (da + db);
          } else if (const int idx = node_of_cell[cell]; idx >= 0) {
            const int b = vox.start[L][a][idx], e = vox.start[L][a][idx + 1];
            if (e > b) {
              double sum = 0;
              for (int q = b; q < e; ++q) sum += vox.crossings[L][a][q].t;
              t = static_cast<float>(sum / (e - b));
            }
          }
          out.crossing[a][cell] = t;
        }
      }
    }
  });
  return out;
}

}  // namespace meniscus::tracker
