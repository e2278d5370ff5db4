// The spectrally refined grid G of paper §3.1, §3.3 and §4: a dense background lattice of
// cells of edge 4h plus the nodes of refined cells, at two refined levels: 2h, where meshes
// are voxelized and tested, and h, where RLS isosurfaces pass (ratio 2). The grid holds only
// shape; fields keep their values in per-level arrays indexed by it. Refined cells own blocks
// of nodes, so finding a node is one array read and some arithmetic (a binary search on the
// rim of the refined region), and the grid's tables cost a small fraction of the values.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "base/vec.hpp"

namespace meniscus::tracker {

using Ijk = std::array<int, 3>;

/// Corner k (0..7, bit a for axis a) of the cell with minimum corner c.
inline Ijk cell_corner(const Ijk& c, int k) { return {c[0] + (k & 1), c[1] + (k >> 1 & 1), c[2] + (k >> 2 & 1)}; }

/// Node k (0..26, x fastest) of the 3x3x3 finest-level (h) nodes on and inside the mesh-level
/// (2h) cell with minimum corner c.
inline Ijk fine_node_of_cell(const Ijk& c, int k) { return {2 * c[0] + k % 3, 2 * c[1] + k / 3 % 3, 2 * c[2] + k / 9}; }

class Srg {
 public:
  static constexpr int kLevels = 3;   ///< 0: background 4h, 1: mesh level 2h, 2: RLS level h
  static constexpr int kFinest = kLevels - 1;
  static constexpr int kMeshLevel = 1;  ///< the level S is voxelized, tested and remeshed on

  Srg() = default;
  /// Background lattice over `domain` (grown to whole 4h cells) with finest spacing h;
  /// nothing refined yet.
  Srg(const Aabb& domain, double h);

  double h() const { return h_; }
  double spacing(int level) const { return h_ * (1 << (kFinest - level)); }
  const Vec3& origin() const { return origin_; }
  const Ijk& cells() const { return cells_; }  ///< background cells per axis
  int cell_count() const { return cells_[0] * cells_[1] * cells_[2]; }

  /// Refines background cells: `level[c]` in 0..2 for every background cell c (linear index
  /// x fastest). A cell at level 2 has nodes at levels 0, 1 and 2. Rebuilds the node tables.
  void refine(const std::vector<std::uint8_t>& level);
  int cell_level(int cell) const { return cell_level_[cell]; }
  const std::vector<std::uint8_t>& cell_levels() const { return cell_level_; }
  int cell_index(const Ijk& c) const { return (c[2] * cells_[1] + c[1]) * cells_[0] + c[0]; }
  Ijk cell_coord(int cell) const;
  /// Background cell containing x (clamped to the lattice).
  Ijk cell_of(const Vec3& x) const;

  /// Nodes of a level, numbered densely: level 0 in (z, y, x) order; a refined level l by
  /// blocks, each refined cell owning the (2^l)^3 nodes at its lower corner (slot order, then
  /// local (z, y, x)), then the rim: nodes on the upper faces of the refined region, whose
  /// owning cell is coarser, in (z, y, x) order.
  int node_count(int level) const {
    return level == 0 ? (cells_[0] + 1) * (cells_[1] + 1) * (cells_[2] + 1)
                      : static_cast<int>(owned_count(level) + rim_[level].size());
  }
  Ijk node_coord(int level, int index) const {
    if (level == 0) {
      const int nx = cells_[0] + 1, ny = cells_[1] + 1;
      return {index % nx, (index / nx) % ny, index / (nx * ny)};
    }
    const size_t owned = owned_count(level);
    if (size_t(index) >= owned) return unpack(rim_[level][index - owned]);
    const int shift = 3 * level, n = 1 << level, local = index & ((1 << shift) - 1);
    const Ijk c = cell_coord(slot_cell_[level][index >> shift]);
    return {c[0] * n + (local & (n - 1)), c[1] * n + ((local >> level) & (n - 1)), c[2] * n + (local >> (2 * level))};
  }
  Vec3 node_position(int level, int index) const { return position(level, node_coord(level, index)); }
  Vec3 position(int level, const Ijk& ijk) const {
    return origin_ + spacing(level) * Vec3(ijk[0], ijk[1], ijk[2]);
  }
  /// Index of the node at integer coordinates of `level`, or -1 if that level has no node there.
  int find_node(int level, const Ijk& ijk) const;
  /// Whether the mesh-level cell with minimum corner c has h nodes (its centre node exists only
  /// when its background cell is refined to the finest level).
  bool has_fine_nodes(const Ijk& c) const { return find_node(kFinest, fine_node_of_cell(c, 13)) >= 0; }
  /// Index at `level` of the node that coincides with node `index` of a finer level, or -1.
  int coarser_twin(int fine_level, int index, int coarse_level) const;

  /// Trilinear stencil of x at the finest level present in x's background cell.
  struct Stencil {
    int level;
    std::array<int, 8> nodes;  ///< corner c has offset (c & 1, c >> 1 & 1, c >> 2 & 1)
    std::array<double, 8> weights;
  };
  Stencil locate(const Vec3& x) const;

  /// Bytes of the grid's own tables (cell levels, node lists, hash tables).
  size_t memory_bytes() const;

 private:
  static std::uint64_t pack(const Ijk& ijk) {
    return (std::uint64_t(std::uint32_t(ijk[2])) << 42) | (std::uint64_t(std::uint32_t(ijk[1])) << 21) |
           std::uint64_t(std::uint32_t(ijk[0]));
  }
  static Ijk unpack(std::uint64_t key) {
    return {int(key & 0x1fffff), int((key >> 21) & 0x1fffff), int(key >> 42)};
  }
  size_t owned_count(int level) const { return slot_cell_[level].size() << (3 * level); }
  /// Slot of the refined cell that owns node `ijk` (non-negative coordinates) of a refined
  /// level as its lower-corner block, or -1 (a rim node, or none).
  int owner_slot(int level, const Ijk& ijk) const;

  double h_ = 0.0;
  Vec3 origin_ = Vec3::Zero();
  Ijk cells_{0, 0, 0};
  std::vector<std::uint8_t> cell_level_;
  bool built_ = false;
  // Refined levels, by blocks: no per-node keys or index tables, so a node costs its values
  // alone (paper §4: the SRG's point is memory). A refined cell's slot is its rank in the bit
  // set of refined cells (a bit per cell, a count per 64 cells); per slot its cell; and the
  // packed coordinates of the rim nodes, sorted.
  std::array<std::vector<std::uint64_t>, kLevels> refined_;
  std::array<std::vector<int>, kLevels> rank_;
  std::array<std::vector<int>, kLevels> slot_cell_;
  std::array<std::vector<std::uint64_t>, kLevels> rim_;
};

}  // namespace meniscus::tracker
