// Spectrally refined grid: background lattice, per-cell refinement levels, blocks of refined nodes.
#include "tracker/srg.hpp"

#include <algorithm>
#include <cmath>

#include "base/check.hpp"

namespace meniscus::tracker {

namespace {

// Set bits of a word, inline (std::popcount is a library call on the x86-64 baseline).
int bit_count(std::uint64_t x) {
  x -= (x >> 1) & 0x5555555555555555ULL;
  x = (x & 0x3333333333333333ULL) + ((x >> 2) & 0x3333333333333333ULL);
  x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0fULL;
  return static_cast<int>((x * 0x0101010101010101ULL) >> 56);
}

// Index of the node at local (i, j, k), each below 2^level, of the block of refined-cell slot.
int block_index(int slot, int level, int i, int j, int k) {
  return (slot << (3 * level)) | (k << (2 * level)) | (j << level) | i;
}

}  // namespace

Srg::Srg(const Aabb& domain, double h) : h_(h), origin_(domain.min) {
  MENISCUS_CHECK(h > 0 && !domain.empty(), "SRG needs a domain and a positive spacing");
  const double H = spacing(0);
  for (int a = 0; a < 3; ++a) {
    cells_[a] = std::max(1, static_cast<int>(std::ceil(domain.size()[a] / H - 1e-9)));
  }
  refine(std::vector<std::uint8_t>(cell_count(), 0));
}

Ijk Srg::cell_coord(int cell) const {
  return {cell % cells_[0], (cell / cells_[0]) % cells_[1], cell / (cells_[0] * cells_[1])};
}

Ijk Srg::cell_of(const Vec3& x) const {
  const Vec3 u = (x - origin_) / spacing(0);
  Ijk c;
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor(u[a]);
    c[a] = std::isfinite(f) ? std::clamp(static_cast<int>(std::clamp(f, -1.0, 1e9)), 0, cells_[a] - 1) : 0;
  }
  return c;
}

void Srg::refine(const std::vector<std::uint8_t>& level) {
  MENISCUS_CHECK(static_cast<int>(level.size()) == cell_count(), "one refinement level per cell");
  if (level == cell_level_ && built_) return;  // the band did not move: keep the tables
  cell_level_ = level;
  built_ = true;
  // Level 0 is every lattice node in (z, y, x) order and needs no table. A refined level's
  // cells take slots in cell order and own the nodes at their lower corner; a node on a
  // refined cell's upper face belongs to the cell above it, or to the rim when that cell is
  // coarser (or outside the lattice).
  for (int l = 1; l < kLevels; ++l) {
    const int n = 1 << l;
    const size_t words = (size_t(cell_count()) + 63) / 64;
    refined_[l].assign(words, 0);
    rank_[l].assign(words, 0);
    slot_cell_[l].clear();
    for (int c = 0; c < cell_count(); ++c) {
      if (c % 64 == 0) rank_[l][c / 64] = static_cast<int>(slot_cell_[l].size());
      if (cell_level_[c] < l) continue;
      refined_[l][c / 64] |= std::uint64_t{1} << (c % 64);
      slot_cell_[l].push_back(c);
    }
    slot_cell_[l].shrink_to_fit();
    std::vector<std::uint64_t>& rim = rim_[l];
    rim.clear();
    for (int c : slot_cell_[l]) {
      const Ijk cc = cell_coord(c);
      for (int k = 0; k <= n; ++k) {
        for (int j = 0; j <= n; ++j) {
          for (int i = 0; i <= n; ++i) {
            if (i < n && j < n && k < n) continue;
            const Ijk ijk = {cc[0] * n + i, cc[1] * n + j, cc[2] * n + k};
            if (owner_slot(l, ijk) < 0) rim.push_back(pack(ijk));
          }
        }
      }
    }
    std::sort(rim.begin(), rim.end());
    rim.erase(std::unique(rim.begin(), rim.end()), rim.end());
    rim.shrink_to_fit();
  }
}

int Srg::owner_slot(int level, const Ijk& ijk) const {
  int cell = 0;
  for (int a = 2; a >= 0; --a) {
    const int c = ijk[a] >> level;
    if (c >= cells_[a]) return -1;
    cell = cell * cells_[a] + c;
  }
  // Rank in the bit set of refined cells: the slots before this cell's word, plus the
  // refined cells before it within the word.
  const std::uint64_t word = refined_[level][cell >> 6], bit = std::uint64_t{1} << (cell & 63);
  if (!(word & bit)) return -1;
  return rank_[level][cell >> 6] + bit_count(word & (bit - 1));
}

int Srg::find_node(int level, const Ijk& ijk) const {
  if (level == 0) {
    for (int a = 0; a < 3; ++a) {
      if (ijk[a] < 0 || ijk[a] > cells_[a]) return -1;
    }
    return (ijk[2] * (cells_[1] + 1) + ijk[1]) * (cells_[0] + 1) + ijk[0];
  }
  if (ijk[0] < 0 || ijk[1] < 0 || ijk[2] < 0) return -1;
  const int slot = owner_slot(level, ijk);
  if (slot >= 0) {
    const int m = (1 << level) - 1;
    return block_index(slot, level, ijk[0] & m, ijk[1] & m, ijk[2] & m);
  }
  const int n = 1 << level;
  for (int a = 0; a < 3; ++a) {
    if (ijk[a] > cells_[a] * n) return -1;
  }
  const auto& rim = rim_[level];
  const auto it = std::lower_bound(rim.begin(), rim.end(), pack(ijk));
  if (it == rim.end() || *it != pack(ijk)) return -1;
  return static_cast<int>(owned_count(level) + (it - rim.begin()));
}

int Srg::coarser_twin(int fine_level, int index, int coarse_level) const {
  const int shift = fine_level - coarse_level;
  const Ijk f = node_coord(fine_level, index);
  const int mask = (1 << shift) - 1;
  if ((f[0] & mask) || (f[1] & mask) || (f[2] & mask)) return -1;
  return find_node(coarse_level, {f[0] >> shift, f[1] >> shift, f[2] >> shift});
}

Srg::Stencil Srg::locate(const Vec3& x) const {
  const Ijk c = cell_of(x);
  Stencil s;
  s.level = cell_level_[cell_index(c)];
  const int n = 1 << s.level;
  const Vec3 local = (x - origin_) / spacing(s.level);
  Ijk base;
  Vec3 frac;
  for (int a = 0; a < 3; ++a) {
    const double fl = std::isfinite(local[a]) ? std::floor(local[a]) : 0.0;
    base[a] = std::clamp(static_cast<int>(std::clamp(fl, -1.0, 1e9)), c[a] * n, c[a] * n + n - 1);
    frac[a] = std::clamp(std::isfinite(local[a]) ? local[a] - base[a] : 0.0, 0.0, 1.0);
  }
  // Corners inside the cell's own block are found from its slot; those on its upper faces
  // belong to a neighbour or the rim.
  const int slot = s.level == 0 ? -1 : owner_slot(s.level, {c[0] * n, c[1] * n, c[2] * n});
  for (int corner = 0; corner < 8; ++corner) {
    const int dx = corner & 1, dy = (corner >> 1) & 1, dz = (corner >> 2) & 1;
    const Ijk q = {base[0] + dx, base[1] + dy, base[2] + dz};
    const int i = q[0] - c[0] * n, j = q[1] - c[1] * n, k = q[2] - c[2] * n;
    const bool own = slot >= 0 && i < n && j < n && k < n;
    s.nodes[corner] = own ? block_index(slot, s.level, i, j, k) : find_node(s.level, q);
    MENISCUS_DCHECK(s.nodes[corner] >= 0, "refined cell without its nodes");
    s.weights[corner] = (dx ? frac[0] : 1 - frac[0]) * (dy ? frac[1] : 1 - frac[1]) * (dz ? frac[2] : 1 - frac[2]);
  }
  return s;
}

size_t Srg::memory_bytes() const {
  size_t b = cell_level_.capacity();
  for (int l = 1; l < kLevels; ++l) {
    b += (rank_[l].capacity() + slot_cell_[l].capacity()) * sizeof(int) +
         (refined_[l].capacity() + rim_[l].capacity()) * sizeof(std::uint64_t);
  }
  return b;
}

}  // namespace meniscus::tracker
