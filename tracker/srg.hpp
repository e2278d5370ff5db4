// The spectrally refined grid G of paper §3.1, §3.3 and §4: a dense background lattice of
// cells of edge 4h plus hash tables of the nodes of refined cells, at two refined levels:
// 2h, where meshes are voxelized and tested, and h, where RLS isosurfaces pass (ratio 2).
// The grid holds only shape; fields keep their values in per-level arrays indexed by it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "base/node_hash.hpp"
#include "base/vec.hpp"

namespace meniscus::tracker {

using Ijk = std::array<int, 3>;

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

  /// Nodes of a level, numbered densely in (z, y, x) order of their coordinates.
  int node_count(int level) const {
    return level == 0 ? (cells_[0] + 1) * (cells_[1] + 1) * (cells_[2] + 1) : static_cast<int>(keys_[level].size());
  }
  Ijk node_coord(int level, int index) const {
    if (level == 0) {
      const int nx = cells_[0] + 1, ny = cells_[1] + 1;
      return {index % nx, (index / nx) % ny, index / (nx * ny)};
    }
    return unpack(keys_[level][index]);
  }
  Vec3 node_position(int level, int index) const { return position(level, node_coord(level, index)); }
  Vec3 position(int level, const Ijk& ijk) const {
    return origin_ + spacing(level) * Vec3(ijk[0], ijk[1], ijk[2]);
  }
  /// Index of the node at integer coordinates of `level`, or -1 if that level has no node there.
  int find_node(int level, const Ijk& ijk) const;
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
  /// Node of `level` at local coordinates (i, j, k) of refined background cell `cell`, or -1.
  int cell_node(int level, int cell, int i, int j, int k) const {
    const int slot = cell_slot_[level].find(std::uint64_t(cell));
    if (slot < 0) return -1;
    const int n = (1 << level) + 1;
    return cell_nodes_[level][(size_t(slot) * n + k) * n * n + size_t(j) * n + i];
  }

  double h_ = 0.0;
  Vec3 origin_ = Vec3::Zero();
  Ijk cells_{0, 0, 0};
  std::vector<std::uint8_t> cell_level_;
  bool built_ = false;
  std::array<std::vector<std::uint64_t>, kLevels> keys_;  // packed coordinates of refined-level nodes
  // Refined levels: a hash table from background cell to its slot, and per slot the indices
  // of the cell's (2^l + 1)^3 nodes, so a lookup costs one hash probe for all of a cell's nodes.
  std::array<NodeHash, kLevels> cell_slot_;
  std::array<std::vector<int>, kLevels> cell_nodes_;
};

}  // namespace meniscus::tracker
