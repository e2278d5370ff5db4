// The slip constraint of Batty et al. 2007 (their "constrain velocity" step), on the faces
// inside the solids and within a cell of them after extrapolation; every face reads the
// extrapolated field, so the result does not depend on the order the faces are visited in.
#include "tracker/fluid/wall_slip.hpp"

#include <tbb/parallel_for.h>

#include <atomic>

namespace meniscus::fluid {

long constrain_to_walls(MacVelocity& vel, const SolidFractions& solids,
                        const std::array<std::vector<std::uint8_t>, 3>& projected) {
  if (!solids.has_solids()) return 0;
  const BlockLayout& L = vel.layout;
  const double dx = L.grid().dx;
  std::array<std::vector<double>, 3> out = vel.u;
  std::atomic<long> set{0};
  for (int a = 0; a < 3; ++a) {
    tbb::parallel_for(0, L.stored_count(), [&](int s) {
      long mine = 0;
      for (long o = long(s) * BlockLayout::kCells; o < long(s + 1) * BlockLayout::kCells; ++o) {
        if (projected[a][o]) continue;
        const Ijk p = L.point(o);
        // The domain's own walls stay closed (a container standing on the domain's floor).
        if ((p[a] <= 0 || p[a] >= L.grid().n[a]) && !(solids.open(a, p[0], p[1], p[2]) > 0)) continue;
        const Vec3 x = vel.face_position(a, p);
        const double d = solids.distance(x);
        if (!(d < dx)) continue;
        const Vec3 n = solids.normal(x);
        const Vec3 v = vel.sample(x);
        // Outside the wall, within a cell of it, the normal part falls linearly to 0 at the wall.
        const double keep = d > 0 ? d / dx : 0.0;
        out[a][o] = (v - (1.0 - keep) * v.dot(n) * n)[a];
        ++mine;
      }
      set += mine;
    });
  }
  vel.u = std::move(out);
  return set;
}

}  // namespace meniscus::fluid
