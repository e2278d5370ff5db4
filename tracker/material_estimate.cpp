// Eq. 11: back-trace, then RLS region material or the weighted (m, d_S) combination on G_old.
#include "tracker/material_estimate.hpp"

#include <tbb/parallel_for.h>

#include <atomic>

namespace meniscus::tracker {

int estimate_materials(MaterialField& field, const Srg& grid, const Voxelization& vox,
                       const std::function<Vec3(const Vec3&)>& back_trace, const PreviousMaterials& previous,
                       const RegionalLevelSet* rls) {
  std::atomic<int> decided{0};
  for (int l = 0; l < Srg::kLevels; ++l) {
    tbb::parallel_for(0, grid.node_count(l), [&](int i) {
      RlsValue& v = field[l][i];
      if (v.code >= 0) return;
      const Vec3 x = back_trace(grid.node_position(l, i));
      if (rls) {
        const int r = rls->sample(x).code;
        if (r > 0) {
          v = {rls->region(r).material, v.d};
          ++decided;
          return;
        }
      }
      if (previous.grid && previous.field) {
        const Srg::Stencil s = previous.grid->locate(x);
        std::array<WeightedRls, 8> terms;
        int n = 0;
        for (int c = 0; c < 8; ++c) {
          const RlsValue& old = (*previous.field)[s.level][s.nodes[c]];
          if (old.code >= 0) terms[n++] = {old, s.weights[c]};  // undecided there: no vote
        }
        if (n > 0) {
          const RlsValue m = weighted_sum(std::span(terms.data(), n));
          v = {m.code, v.d};
          ++decided;
          return;
        }
      }
      v = {vox.states[l][i].material, v.d};
      ++decided;
    });
  }
  return decided;
}

}  // namespace meniscus::tracker
