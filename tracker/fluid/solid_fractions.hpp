// Open area fractions of the fluid grid's faces against static solids (containers and
// obstacles), for the variational pressure projection of Batty et al. 2007: a face's flux and
// its pressure coupling are both weighted by the fraction of it that is not solid, which
// keeps the system symmetric positive definite and lets no liquid through the walls.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "tracker/cell_materials.hpp"

namespace meniscus::fluid {

using tracker::CellGrid;

/// Signed distance to the union of the solids, negative inside.
using SolidSdf = std::function<double(const Vec3&)>;

class SolidFractions {
 public:
  SolidFractions() = default;
  /// Fractions from `sdf` (none: only the domain walls). `open_top`: the domain's +y side is
  /// open to the air instead of a wall.
  SolidFractions(const CellGrid& grid, const SolidSdf& sdf, bool open_top, int samples_per_axis = 4);

  /// Open fraction of face (i, j, k) of axis a (the low-a face of cell (i, j, k)), in [0, 1].
  double open(int a, int i, int j, int k) const {
    const int ijk[3] = {i, j, k};
    for (int d = 0; d < 3; ++d) {
      if (d != a && (ijk[d] < 0 || ijk[d] >= grid_.n[d])) return 0.0;  // not a face of the domain
    }
    const int c = ijk[a];
    if (c <= 0) return 0.0;
    if (c >= grid_.n[a]) return c == grid_.n[a] && a == 1 && open_top_ ? 1.0 : 0.0;
    return fraction_[a].empty() ? 1.0 : fraction_[a][index(i, j, k)];
  }
  bool open_top() const { return open_top_; }
  /// Whether the centre of cell (i, j, k) lies inside a solid (false outside the grid).
  bool center_in_solid(int i, int j, int k) const {
    if (center_solid_.empty() || i < 0 || j < 0 || k < 0 || i >= grid_.n[0] || j >= grid_.n[1] || k >= grid_.n[2]) {
      return false;
    }
    return center_solid_[(size_t(k) * grid_.n[1] + j) * grid_.n[0] + i];
  }
  bool has_solids() const { return !fraction_[0].empty(); }
  /// Signed distance to the solids at x (negative inside; +infinity without solids).
  double distance(const Vec3& x) const;
  /// Unit outward normal of the solids at x (the SDF's gradient; zero where it has none).
  Vec3 normal(const Vec3& x) const;
  size_t memory_bytes() const { return 3 * fraction_[0].size() * sizeof(float) + center_solid_.size(); }

 private:
  size_t index(int i, int j, int k) const { return (size_t(k) * (grid_.n[1] + 1) + j) * (grid_.n[0] + 1) + i; }
  CellGrid grid_;
  SolidSdf sdf_;
  bool open_top_ = false;
  std::array<std::vector<float>, 3> fraction_;  // per face lattice point, (n + 1)^3
  std::vector<std::uint8_t> center_solid_;      // per cell
};

}  // namespace meniscus::fluid
