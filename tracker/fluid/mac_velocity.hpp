// Staggered (MAC) velocity on the sparse block grid: component a lives on the low-a face of
// each cell, at first_center + dx * (ijk - e_a / 2). Sampled trilinearly per component, which
// is what the tracker's RK3 vertex advection and RLS backtraces read (§4).
#pragma once

#include <array>
#include <vector>

#include "tracker/fluid/block_layout.hpp"
#include "tracker/velocity_field.hpp"

namespace meniscus::fluid {

struct MacVelocity final : tracker::VelocityField {
  BlockLayout layout;
  std::array<std::vector<double>, 3> u;  ///< per axis, laid out by `layout`; 0 where not stored

  /// Position of face (i, j, k) of axis a.
  Vec3 face_position(int a, const Ijk& ijk) const {
    Vec3 p = layout.grid().center(ijk[0], ijk[1], ijk[2]);
    p[a] -= 0.5 * layout.grid().dx;
    return p;
  }
  /// Trilinear sample of one component of `field` (laid out by `layout`) at x; optionally the
  /// smallest and largest of the eight values it blends (for BFECC's clamp).
  double sample(int a, const std::vector<double>& field, const Vec3& x, double* lo = nullptr, double* hi = nullptr) const;
  Vec3 sample(const Vec3& x) const { return {sample(0, u[0], x), sample(1, u[1], x), sample(2, u[2], x)}; }
  /// The field is frozen over a substep: the time is ignored.
  Vec3 at(const Vec3& x, double) const override { return sample(x); }
};

}  // namespace meniscus::fluid
