// Jacobi-style layers (every face of a layer reads the previous layer), so the result does
// not depend on the visiting order or the thread count.
#include "tracker/fluid/extrapolate_faces.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace meniscus::fluid {

void extrapolate_faces(MacVelocity& vel, std::array<std::vector<std::uint8_t>, 3>& valid_all, int layers,
                       const std::function<bool(int, const Ijk&)>& fillable) {
  const BlockLayout& L = vel.layout;
  for (int a = 0; a < 3; ++a) {
    std::vector<std::uint8_t>& valid = valid_all[a];
    std::vector<double>& u = vel.u[a];
    for (int layer = 0; layer < layers; ++layer) {
      std::vector<double> next_u = u;
      std::vector<std::uint8_t> next_valid = valid;
      std::vector<std::uint8_t> grew(L.stored_count(), 0);
      tbb::parallel_for(0, L.stored_count(), [&](int s) {
        for (long o = long(s) * BlockLayout::kCells; o < long(s + 1) * BlockLayout::kCells; ++o) {
          if (valid[o]) continue;
          const Ijk p = L.point(o);
          if (!fillable(a, p)) continue;
          double sum = 0;
          int count = 0;
          for (int d = 0; d < 3; ++d) {
            for (int sgn = -1; sgn <= 1; sgn += 2) {
              Ijk q = p;
              q[d] += sgn;
              const long oq = L.offset(q[0], q[1], q[2]);
              if (oq >= 0 && valid[oq]) sum += u[oq], ++count;
            }
          }
          if (count) {
            next_u[o] = sum / count;
            next_valid[o] = 1;
            grew[s] = 1;
          }
        }
      });
      u.swap(next_u);
      valid.swap(next_valid);
      if (std::none_of(grew.begin(), grew.end(), [](std::uint8_t g) { return g; })) break;
    }
  }
}

}  // namespace meniscus::fluid
