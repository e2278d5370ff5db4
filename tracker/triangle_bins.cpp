// Centroid bins of S's triangles with incremental updates after a splice.
#include "tracker/triangle_bins.hpp"

#include <algorithm>
#include <unordered_set>

namespace meniscus::tracker {
namespace {

std::uint64_t key(const Ijk& c) {
  // 21 bits per axis with an offset, as MarkedCells does, so cells just outside the lattice have keys.
  return (std::uint64_t(c[2] + 2) << 42) | (std::uint64_t(c[1] + 2) << 21) | std::uint64_t(c[0] + 2);
}

}  // namespace

TriangleBins::TriangleBins(const SurfaceMesh& mesh, const MarkedCells& lattice)
    : origin_(lattice.origin()), spacing_(lattice.spacing()), bin_(mesh.triangle_count()) {
  bin_.reserve(mesh.triangle_count() + mesh.triangle_count() / 8 + 1024);  // as topology_pass reserves S
  bins_.reserve(mesh.triangle_count() / 4 + 16);
  for (int t = 0; t < mesh.triangle_count(); ++t) insert(bin_[t] = bin_of(mesh, t), t);
}

std::uint64_t TriangleBins::bin_of(const SurfaceMesh& mesh, int t) const {
  const auto& v = mesh.triangles()[t].v;
  const Vec3 c = (mesh.positions()[v[0]] + mesh.positions()[v[1]] + mesh.positions()[v[2]]) / 3.0;
  const MarkedCells lattice(origin_, spacing_);
  return key(lattice.cell_of(c));
}

void TriangleBins::insert(std::uint64_t bin, int t) { bins_[bin].push_back(t); }

void TriangleBins::erase(std::uint64_t bin, int t) {
  auto it = bins_.find(bin);
  if (it == bins_.end()) return;
  std::erase(it->second, t);
  if (it->second.empty()) bins_.erase(it);
}

std::vector<int> TriangleBins::near(const MarkedCells& cells, int reach) const {
  std::unordered_set<std::uint64_t> seen;
  std::vector<int> out;
  const int w = 2 * reach + 1;
  for (const Ijk& c : cells.sorted()) {
    for (int d = 0; d < w * w * w; ++d) {
      const std::uint64_t k = key({c[0] + d % w - reach, c[1] + d / w % w - reach, c[2] + d / (w * w) - reach});
      if (!seen.insert(k).second) continue;
      auto it = bins_.find(k);
      if (it != bins_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

void TriangleBins::replaced(const SurfaceMesh& mesh, std::span<const int> removed, int added,
                            std::span<const std::pair<int, int>> moves) {
  for (int t : removed) erase(bin_[t], t);
  // The first added triangles took the removed slots in order; the rest were appended.
  const int filled = std::min<int>(added, static_cast<int>(removed.size()));
  bin_.resize(std::max<size_t>(bin_.size(), mesh.triangle_count()));
  for (int k = 0; k < filled; ++k) insert(bin_[removed[k]] = bin_of(mesh, removed[k]), removed[k]);
  for (int t = static_cast<int>(mesh.triangle_count()) - (added - filled); t < mesh.triangle_count(); ++t) {
    insert(bin_[t] = bin_of(mesh, t), t);
  }
  for (const auto& [from, to] : moves) {
    auto& list = bins_[bin_[from]];
    std::replace(list.begin(), list.end(), from, to);
    bin_[to] = bin_[from];
  }
  bin_.resize(mesh.triangle_count());
}

}  // namespace meniscus::tracker
