// Sparse storage of the fluid grid (paper §4: the solver lives on a hash grid coarser than the
// tracker's): the cell lattice is cut into blocks of 8^3; fields keep values only for stored
// blocks. Air far from every liquid needs no storage. The block lattice covers n + 1 cells per
// axis so that every face of the domain has a slot (face (i, j, k) of axis a is the low-a face
// of cell (i, j, k)).
#pragma once

#include <cstdint>
#include <vector>

#include "tracker/cell_materials.hpp"

namespace meniscus::fluid {

using tracker::CellGrid;
using tracker::Ijk;

class BlockLayout {
 public:
  static constexpr int kShift = 3;
  static constexpr int kSize = 1 << kShift;            ///< cells per block edge
  static constexpr int kCells = kSize * kSize * kSize;  ///< cells per block

  BlockLayout() = default;
  explicit BlockLayout(const CellGrid& grid);

  /// Stores exactly the blocks with `stored[b]` set (b: linear block index, x fastest).
  void assign(const std::vector<std::uint8_t>& stored);

  const CellGrid& grid() const { return grid_; }
  const Ijk& blocks() const { return blocks_; }
  int block_count() const { return blocks_[0] * blocks_[1] * blocks_[2]; }
  int block_index(int bi, int bj, int bk) const { return (bk * blocks_[1] + bj) * blocks_[0] + bi; }
  Ijk block_coord(int b) const { return {b % blocks_[0], (b / blocks_[0]) % blocks_[1], b / (blocks_[0] * blocks_[1])}; }
  /// Stored blocks, ascending block index; slot s holds values [s * kCells, (s + 1) * kCells).
  const std::vector<int>& stored_blocks() const { return stored_; }
  int stored_count() const { return static_cast<int>(stored_.size()); }
  int slot_of_block(int b) const { return slot_[b]; }
  size_t value_count() const { return stored_.size() * size_t(kCells); }

  /// Offset of lattice point (i, j, k) into a field, or -1 if its block is not stored or it
  /// lies outside the block lattice.
  long offset(int i, int j, int k) const {
    if (unsigned(i) >= unsigned(span_[0]) || unsigned(j) >= unsigned(span_[1]) || unsigned(k) >= unsigned(span_[2])) {
      return -1;
    }
    const int s = slot_[block_index(i >> kShift, j >> kShift, k >> kShift)];
    if (s < 0) return -1;
    return long(s) * kCells + (((k & (kSize - 1)) << kShift | (j & (kSize - 1))) << kShift | (i & (kSize - 1)));
  }
  /// Lattice point of value `o` (inverse of offset).
  Ijk point(long o) const {
    const Ijk b = block_coord(stored_[o / kCells]);
    const int l = int(o % kCells);
    return {b[0] * kSize + (l & (kSize - 1)), b[1] * kSize + (l >> kShift & (kSize - 1)), b[2] * kSize + (l >> (2 * kShift))};
  }

  /// The values of `field` (laid out by `from`) laid out by this layout; new slots get `fill`.
  std::vector<double> remap(const BlockLayout& from, const std::vector<double>& field, double fill = 0.0) const;

 private:
  CellGrid grid_;
  Ijk blocks_{0, 0, 0};
  Ijk span_{0, 0, 0};  // lattice points covered: n + 1 per axis
  std::vector<int> slot_;
  std::vector<int> stored_;
};

}  // namespace meniscus::fluid
