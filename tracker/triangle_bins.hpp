// Triangles of S binned by the lattice cell of their centroid, kept up to date as remeshing
// splices patches into S: a remesh attempt finds the part of S around its cells here instead
// of scanning S, so its cost follows the region, not the size of S (paper §6.1 is local).
#pragma once

#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "tracker/marked_cells.hpp"
#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

class TriangleBins {
 public:
  /// Bins every triangle of `mesh` on the lattice of `cells` (its origin and spacing).
  TriangleBins(const SurfaceMesh& mesh, const MarkedCells& lattice);

  /// Triangles whose centroid lies within `reach` cells (Chebyshev) of a cell of `cells`, ascending.
  std::vector<int> near(const MarkedCells& cells, int reach) const;
  /// Follows SurfaceMesh::replace_triangles (its arguments and the moves it returned).
  void replaced(const SurfaceMesh& mesh, std::span<const int> removed, int added,
                std::span<const std::pair<int, int>> moves);

 private:
  std::uint64_t bin_of(const SurfaceMesh& mesh, int t) const;
  void insert(std::uint64_t bin, int t);
  void erase(std::uint64_t bin, int t);
  Vec3 origin_;
  double spacing_;
  std::unordered_map<std::uint64_t, std::vector<int>> bins_;
  std::vector<std::uint64_t> bin_;  // per triangle slot
};

}  // namespace meniscus::tracker
