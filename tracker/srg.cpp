// Spectrally refined grid: background lattice, per-cell refinement levels, node hash tables.
#include "tracker/srg.hpp"

#include <algorithm>
#include <cmath>

#include "base/check.hpp"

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
  if (level == cell_level_ && built_) return;  // the band did not move: keep the tables
  cell_level_ = level;
  built_ = true;
  // Level 0 is every lattice node in (z, y, x) order and needs no table.
  // Refined levels: the nodes of every cell refined at least that far, deduplicated by key;
  // sorting the packed keys gives (z, y, x) order, so numbering is deterministic.
  for (int l = 1; l < kLevels; ++l) {
    const int n = 1 << l, m = n + 1;  // refined cells per background cell edge, nodes per edge
    std::vector<int> refined;
    for (int c = 0; c < cell_count(); ++c) {
      if (cell_level_[c] >= l) refined.push_back(c);
    }
    std::vector<std::uint64_t> keys;
    keys.reserve(refined.size() * m * m * m);
    for (int c : refined) {
      const Ijk cc = cell_coord(c);
      for (int k = 0; k <= n; ++k) {
        for (int j = 0; j <= n; ++j) {
          for (int i = 0; i <= n; ++i) keys.push_back(pack({cc[0] * n + i, cc[1] * n + j, cc[2] * n + k}));
        }
      }
    }
    std::vector<std::uint64_t>& unique = keys_[l];
    unique = keys;
    std::sort(unique.begin(), unique.end());
    unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
    unique.shrink_to_fit();
    NodeHash index;
    index.reserve(unique.size());
    for (size_t i = 0; i < unique.size(); ++i) index.insert(unique[i], static_cast<int>(i));
    cell_slot_[l].reserve(refined.size());
    cell_nodes_[l].resize(keys.size());
    for (size_t s = 0; s < refined.size(); ++s) cell_slot_[l].insert(std::uint64_t(refined[s]), static_cast<int>(s));
    for (size_t i = 0; i < keys.size(); ++i) cell_nodes_[l][i] = index.find(keys[i]);
  }
}

int Srg::find_node(int level, const Ijk& ijk) const {
  if (level == 0) {
    for (int a = 0; a < 3; ++a) {
      if (ijk[a] < 0 || ijk[a] > cells_[a]) return -1;
    }
    return (ijk[2] * (cells_[1] + 1) + ijk[1]) * (cells_[0] + 1) + ijk[0];
  }
  // The node lies in up to eight cells (on faces and corners); any refined one knows it.
  const int n = 1 << level;
  Ijk c, r;
  for (int a = 0; a < 3; ++a) {
    if (ijk[a] < 0 || ijk[a] > cells_[a] * n) return -1;
    c[a] = std::min(ijk[a] / n, cells_[a] - 1);
    r[a] = ijk[a] - c[a] * n;
  }
  for (int alt = 0; alt < 8; ++alt) {
    Ijk cc = c, rr = r;
    bool ok = true;
    for (int a = 0; a < 3 && ok; ++a) {
      if (!(alt >> a & 1)) continue;
      ok = rr[a] == 0 && cc[a] > 0;  // step into the neighbour that shares this face
      --cc[a];
      rr[a] = n;
    }
    if (!ok || cell_level_[cell_index(cc)] < level) continue;
    return cell_node(level, cell_index(cc), rr[0], rr[1], rr[2]);
  }
  return -1;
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
  const int cell = cell_index(c);
  for (int corner = 0; corner < 8; ++corner) {
    const int dx = corner & 1, dy = (corner >> 1) & 1, dz = (corner >> 2) & 1;
    const Ijk q = {base[0] + dx, base[1] + dy, base[2] + dz};
    s.nodes[corner] = s.level == 0 ? find_node(0, q) : cell_node(s.level, cell, q[0] - c[0] * n, q[1] - c[1] * n, q[2] - c[2] * n);
    MENISCUS_DCHECK(s.nodes[corner] >= 0, "refined cell without its nodes");
    s.weights[corner] = (dx ? frac[0] : 1 - frac[0]) * (dy ? frac[1] : 1 - frac[1]) * (dz ? frac[2] : 1 - frac[2]);
  }
  return s;
}

size_t Srg::memory_bytes() const {
  size_t b = cell_level_.capacity();
  for (int l = 0; l < kLevels; ++l) {
    b += keys_[l].capacity() * sizeof(std::uint64_t) + cell_slot_[l].memory_bytes() + cell_nodes_[l].capacity() * sizeof(int);
  }
  return b;
}

}  // namespace meniscus::tracker
