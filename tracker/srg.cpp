// Spectrally refined grid: background lattice, per-cell refinement levels, node hash tables.
#include "tracker/srg.hpp"

#include <algorithm>
#include <cmath>

#include "tracker/check.hpp"

namespace meniscus::tracker {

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
  cell_level_ = level;
  // Level 0: every lattice node, in (z, y, x) order.
  nodes_[0].clear();
  nodes_[0].reserve(size_t(cells_[0] + 1) * (cells_[1] + 1) * (cells_[2] + 1));
  for (int k = 0; k <= cells_[2]; ++k) {
    for (int j = 0; j <= cells_[1]; ++j) {
      for (int i = 0; i <= cells_[0]; ++i) nodes_[0].push_back({i, j, k});
    }
  }
  // Refined levels: the nodes of every cell refined at least that far, deduplicated by key;
  // sorting the packed keys gives (z, y, x) order, so numbering is deterministic.
  for (int l = 1; l < kLevels; ++l) {
    const int n = 1 << l;  // refined cells per background cell edge
    std::vector<std::uint64_t> keys;
    for (int c = 0; c < cell_count(); ++c) {
      if (cell_level_[c] < l) continue;
      const Ijk cc = cell_coord(c);
      for (int k = 0; k <= n; ++k) {
        for (int j = 0; j <= n; ++j) {
          for (int i = 0; i <= n; ++i) keys.push_back(pack({cc[0] * n + i, cc[1] * n + j, cc[2] * n + k}));
        }
      }
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    nodes_[l].resize(keys.size());
    index_[l].reserve(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) {
      const std::uint64_t key = keys[i];
      nodes_[l][i] = {int(key & 0x1fffff), int((key >> 21) & 0x1fffff), int(key >> 42)};
      index_[l].insert(key, static_cast<int>(i));
    }
  }
}

int Srg::find_node(int level, const Ijk& ijk) const {
  if (level == 0) {
    for (int a = 0; a < 3; ++a) {
      if (ijk[a] < 0 || ijk[a] > cells_[a]) return -1;
    }
    return (ijk[2] * (cells_[1] + 1) + ijk[1]) * (cells_[0] + 1) + ijk[0];
  }
  if (ijk[0] < 0 || ijk[1] < 0 || ijk[2] < 0) return -1;
  return index_[level].find(pack(ijk));
}

int Srg::coarser_twin(int fine_level, int index, int coarse_level) const {
  const int shift = fine_level - coarse_level;
  const Ijk& f = nodes_[fine_level][index];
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
  for (int corner = 0; corner < 8; ++corner) {
    const int dx = corner & 1, dy = (corner >> 1) & 1, dz = (corner >> 2) & 1;
    s.nodes[corner] = find_node(s.level, {base[0] + dx, base[1] + dy, base[2] + dz});
    MENISCUS_DCHECK(s.nodes[corner] >= 0, "refined cell without its nodes");
    s.weights[corner] = (dx ? frac[0] : 1 - frac[0]) * (dy ? frac[1] : 1 - frac[1]) * (dz ? frac[2] : 1 - frac[2]);
  }
  return s;
}

size_t Srg::memory_bytes() const {
  size_t b = cell_level_.capacity();
  for (int l = 0; l < kLevels; ++l) b += nodes_[l].capacity() * sizeof(Ijk) + index_[l].memory_bytes();
  return b;
}

}  // namespace meniscus::tracker
