// The material of every cell of a uniform cell-centred grid, and where interfaces cross the
// segments between neighbouring cell centres: what the tracker hands the fluid solver each
// substep (paper §4: "the tracker supplies the material of every cell"). The mesh part comes
// from the grid-scanning voxelization (§5.1) on a grid whose nodes are the cell centres; RLS
// regions (§3.3) override it inside themselves.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "tracker/regional_level_set.hpp"
#include "tracker/srg.hpp"
#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

/// A uniform grid of n[0] x n[1] x n[2] cells of edge dx; cell (0,0,0) has its centre at
/// `first_center`. Cells are numbered x fastest.
struct CellGrid {
  Vec3 first_center = Vec3::Zero();
  double dx = 1.0;
  Ijk n{0, 0, 0};

  /// Cells of edge dx from box.min that cover the box (at least 2 per axis).
  static CellGrid covering(const Aabb& box, double dx) {
    CellGrid g;
    g.dx = dx;
    g.first_center = box.min + Vec3::Constant(0.5 * dx);
    for (int a = 0; a < 3; ++a) g.n[a] = std::max(2, static_cast<int>(std::ceil(box.size()[a] / dx - 1e-6)));
    return g;
  }
  int count() const { return n[0] * n[1] * n[2]; }
  int index(int i, int j, int k) const { return (k * n[1] + j) * n[0] + i; }
  Vec3 center(int i, int j, int k) const { return first_center + dx * Vec3(i, j, k); }
  bool inside(const Ijk& c) const {
    return c[0] >= 0 && c[1] >= 0 && c[2] >= 0 && c[0] < n[0] && c[1] < n[1] && c[2] < n[2];
  }
};

struct CellMaterials {
  CellGrid grid;
  std::vector<MaterialId> material;  ///< per cell; air where no material's surface encloses it
  /// Per axis a and cell c: where the interface crosses the segment from c's centre to its
  /// +a neighbour's, as a fraction of dx from c (0..1); -1 where both have the same material
  /// or c is the last cell along a. With several crossings, their mean.
  std::array<std::vector<float>, 3> crossing;
  /// Whether cell c holds a liquid (false outside the grid).
  bool liquid(const Ijk& c) const { return grid.inside(c) && material[grid.index(c[0], c[1], c[2])] >= kFirstLiquid; }
};

/// Samples S (and the RLS, if any) at every cell centre of one grid. Keeps the scanning grid
/// between calls, since the fluid grid does not change.
class CellMaterialSampler {
 public:
  explicit CellMaterialSampler(const CellGrid& grid);
  CellMaterials sample(const SurfaceMesh& mesh, const std::optional<RegionalLevelSet>& rls) const;
  const CellGrid& grid() const { return grid_; }

 private:
  CellGrid grid_;
  Srg scan_;  // fully refined; its finest nodes are the cell centres
};

}  // namespace meniscus::tracker
