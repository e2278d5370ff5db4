// Liquid velocity extended over the air faces next to the liquids, layer by layer.
#include "tracker/fluid/surface_velocity.hpp"

#include <tbb/parallel_for.h>

#include "tracker/fluid/extrapolate_faces.hpp"

namespace meniscus::fluid {

MacVelocity surface_velocity(const MacVelocity& vel, const tracker::CellMaterials& materials,
                             const SolidFractions& solids, int layers) {
  MacVelocity out = vel;
  const BlockLayout& L = vel.layout;
  const tracker::CellGrid& g = materials.grid;
  const auto in_domain = [&](int a, const Ijk& p) {
    for (int d = 0; d < 3; ++d) {
      if (p[d] < 0 || p[d] > g.n[d] - (d == a ? 0 : 1)) return false;
    }
    return true;
  };
  // Valid: faces of liquid cells, and the walls' (closed) faces with what the walls allow.
  // Lattice points outside the domain are neither sources nor filled.
  std::array<std::vector<std::uint8_t>, 3> valid;
  for (int a = 0; a < 3; ++a) {
    valid[a].assign(out.u[a].size(), 1);
    tbb::parallel_for(0, L.stored_count(), [&](int s) {
      for (long o = long(s) * BlockLayout::kCells; o < long(s + 1) * BlockLayout::kCells; ++o) {
        const Ijk p = L.point(o);
        Ijk below = p;
        --below[a];
        if (!in_domain(a, p)) valid[a][o] = 0;
        else if (!materials.liquid(p) && !materials.liquid(below) && solids.open(a, p[0], p[1], p[2]) > 0) valid[a][o] = 0;
      }
    });
  }
  // Faces the layers do not reach keep the air's velocity (extrapolate_faces leaves them).
  extrapolate_faces(out, valid, layers, in_domain);
  return out;
}

}  // namespace meniscus::fluid
