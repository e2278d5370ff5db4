// A set of marked cells of one lattice level (the complex regions of paper §5.3 that §6.1
// remeshes), with the lattice geometry the clipping and the remeshing share: cell (i, j, k)
// spans origin + spacing * [i, i + 1] x [j, j + 1] x [k, k + 1].
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "tracker/srg.hpp"

namespace meniscus::tracker {

class MarkedCells {
 public:
  MarkedCells(const Vec3& origin, double spacing) : origin_(origin), spacing_(spacing) {}

  void insert(const Ijk& c) { set_.insert(key(c)); }
  bool contains(const Ijk& c) const { return set_.count(key(c)) > 0; }
  int size() const { return static_cast<int>(set_.size()); }
  bool empty() const { return set_.empty(); }
  /// The cells in ascending (z, y, x) order, so results never follow the hash order.
  std::vector<Ijk> sorted() const {
    std::vector<std::uint64_t> keys(set_.begin(), set_.end());
    std::sort(keys.begin(), keys.end());
    std::vector<Ijk> out;
    out.reserve(keys.size());
    for (std::uint64_t k : keys) out.push_back(unkey(k));
    return out;
  }

  const Vec3& origin() const { return origin_; }
  double spacing() const { return spacing_; }
  /// The coordinate of lattice plane `index` along `axis`; every stage computes it this way,
  /// so points put on a plane compare equal to it.
  double plane(int axis, int index) const { return origin_[axis] + spacing_ * index; }
  /// Lattice coordinate of x along an axis in cell units (floor gives the cell).
  double coordinate(int axis, double x) const { return (x - origin_[axis]) / spacing_; }
  /// Id of the lattice edge from node `lower` to its +axis neighbour: 56 bits (coordinates
  /// below 2^18 - 1), so that id * 64 + material still fits.
  static std::uint64_t edge_id(const Ijk& lower, int axis) {
    return (((std::uint64_t(lower[2] + 1) << 36) | (std::uint64_t(lower[1] + 1) << 18) | std::uint64_t(lower[0] + 1))
            << 2) | std::uint64_t(axis);
  }
  Ijk cell_of(const Vec3& x) const {
    return {static_cast<int>(std::floor(coordinate(0, x[0]))), static_cast<int>(std::floor(coordinate(1, x[1]))),
            static_cast<int>(std::floor(coordinate(2, x[2])))};
  }

 private:
  static std::uint64_t key(const Ijk& c) {
    // Offset so that the cells just outside the lattice (index -1) have keys too.
    return (std::uint64_t(c[2] + 1) << 42) | (std::uint64_t(c[1] + 1) << 21) | std::uint64_t(c[0] + 1);
  }
  static Ijk unkey(std::uint64_t k) {
    return {int(k & 0x1fffff) - 1, int((k >> 21) & 0x1fffff) - 1, int(k >> 42) - 1};
  }
  Vec3 origin_;
  double spacing_;
  std::unordered_set<std::uint64_t> set_;
};

}  // namespace meniscus::tracker
