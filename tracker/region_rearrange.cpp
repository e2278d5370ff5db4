// Connected components of equal region codes across all SRG levels, by union-find: nodes
// join along grid edges of their level (unless a finer level has a node on that edge, whose
// finer path decides), and with their coincident twins on the other levels.
#include "tracker/region_rearrange.hpp"

#include "base/union_find.hpp"

namespace meniscus::tracker {

int rearrange_regions(RegionalLevelSet& rls, std::vector<int>* sources) {
  const Srg& g = rls.grid();
  RegionalLevelSet::LevelValues values = rls.values();
  std::array<int, Srg::kLevels> base{};
  int total = 0;
  for (int l = Srg::kLevels - 1; l >= 0; --l) base[l] = total, total += g.node_count(l);
  UnionFind sets(total);
  auto unite = [&](int a, int b) { sets.unite(a, b); };
  for (int l = 0; l < Srg::kLevels; ++l) {
    for (int i = 0; i < g.node_count(l); ++i) {
      const int code = values[l][i].code;
      if (code <= 0) continue;
      const Ijk p = g.node_coord(l, i);
      for (int a = 0; a < 3; ++a) {
        Ijk q = p;
        ++q[a];
        const int j = g.find_node(l, q);
        if (j < 0 || values[l][j].code != code) continue;
        if (l < Srg::kFinest) {
          Ijk mid = {2 * p[0], 2 * p[1], 2 * p[2]};
          ++mid[a];
          if (g.find_node(l + 1, mid) >= 0) continue;
        }
        unite(base[l] + i, base[l] + j);
      }
      if (l > 0) {
        const int twin = g.coarser_twin(l, i, l - 1);
        if (twin >= 0 && values[l - 1][twin].code == code) unite(base[l] + i, base[l - 1] + twin);
      }
    }
  }
  // The first component met of each code (finest level first, by index) keeps the code.
  std::vector<int> keeper(rls.region_count(), -1);
  std::vector<int> new_code(total, -1);
  int added = 0;
  for (int l = Srg::kLevels - 1; l >= 0; --l) {
    for (int i = 0; i < g.node_count(l); ++i) {
      RlsValue& v = values[l][i];
      if (v.code <= 0) continue;
      const int r = sets.find(base[l] + i);
      if (new_code[r] < 0) {
        if (keeper[v.code] < 0) {
          keeper[v.code] = r;
          new_code[r] = v.code;
        } else {
          const RegionInfo info = rls.region(v.code);
          new_code[r] = rls.add_region(info.material);
          rls.region(new_code[r]).adjacent = info.adjacent;
          rls.region(new_code[r]).attached = info.attached;  // the cavity in S holds both pieces
          keeper.push_back(r);
          if (sources) sources->push_back(v.code);
          ++added;
        }
      }
      v.code = new_code[r];
    }
  }
  rls.assign(g, std::move(values));
  return added;
}

}  // namespace meniscus::tracker
