// Regions end at the lattice's walls (a pool, a layer, a drop that reaches a wall): the
// outermost nodes are ether, at distance 0 where they were in a region, so the contour closes
// every region with a cap at the wall, as a mesh body's faces on the domain's walls close it.
// (Bodies start clipped to the domain, which may end short of the lattice: their caps lie on
// the domain's walls, where the ether's distances put them.)
#include <tbb/parallel_for.h>

#include "tracker/regional_level_set.hpp"

namespace meniscus::tracker {

void RegionalLevelSet::close_at_walls(const Srg& grid, LevelValues& values) {
  for (int l = 0; l < Srg::kLevels; ++l) {
    const int n = 1 << l;
    const Ijk last = {grid.cells()[0] * n, grid.cells()[1] * n, grid.cells()[2] * n};
    tbb::parallel_for(0, grid.node_count(l), [&](int i) {
      if (values[l][i].code == 0) return;
      const Ijk p = grid.node_coord(l, i);
      bool wall = false;
      for (int a = 0; a < 3; ++a) wall = wall || p[a] == 0 || p[a] == last[a];
      if (wall) values[l][i] = {0, 0.0};
    });
  }
}

}  // namespace meniscus::tracker
