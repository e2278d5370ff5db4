// Alg. 1's detection and type-1 operation stages in order, each timed.
#include "tracker/topology_pass.hpp"

#include <cmath>

#include "tracker/material_estimate.hpp"
#include "tracker/stopwatch.hpp"
#include "tracker/voxelize.hpp"

namespace meniscus::tracker {

TopologyStats resolve_topology(SurfaceMesh& mesh, double h, const TopologyOptions& options,
                               const std::function<Vec3(const Vec3&)>& back_trace, TopologyMemory& memory) {
  TopologyStats stats;
  if (mesh.triangle_count() == 0) return stats;
  Stopwatch clock;
  Aabb domain = mesh.bounds();
  const double pad = (options.band + 8.0) * h;
  domain.min -= Vec3::Constant(pad);
  domain.max += Vec3::Constant(pad);
  // The lattice stays where it was from pass to pass: its origin on a multiple of 4h.
  for (int a = 0; a < 3; ++a) domain.min[a] = 4 * h * std::floor(domain.min[a] / (4 * h));
  auto grid = std::make_unique<Srg>(domain, h);
  grid->refine(mesh_band_levels(mesh, *grid, options.band, {}));
  const Voxelization vox = voxelize(mesh, *grid);
  MaterialField field = material_field(mesh, *grid, vox, 4.0 * h);
  stats.voxelize_seconds = clock.lap();

  for (const RlsValue& v : field[1]) stats.invalid_nodes += v.code < 0;
  if (stats.invalid_nodes > 0) {
    const PreviousMaterials previous{memory.grid.get(), memory.grid ? &memory.field : nullptr};
    const auto identity = [](const Vec3& x) { return x; };
    estimate_materials(field, *grid, vox, back_trace ? back_trace : identity, previous, nullptr);
  }
  stats.estimate_seconds = clock.lap();

  const std::vector<Ijk> necks = options.split_thin_necks ? thin_neck_cells(mesh, *grid, vox) : std::vector<Ijk>{};
  stats.thin_necks = static_cast<int>(necks.size());
  const CellTestResult test = cell_test(*grid, vox, necks);
  stats.cells_tested = test.cells_tested;
  stats.complex_cells = static_cast<int>(test.complex_cells.size());
  stats.regions = static_cast<int>(test.regions.size());
  stats.ridging_edges = test.ridging_edges;
  stats.ditching_edges = test.ditching_edges;
  stats.cell_test_seconds = clock.lap();

  if (!test.regions.empty()) {
    std::vector<Ijk> marked;
    for (const auto& r : test.regions) marked.insert(marked.end(), r.begin(), r.end());
    stats.remesh = remesh_cells(mesh, *grid, vox, field, marked, options.remesh);
  }
  stats.remesh_seconds = clock.lap();
  memory.grid = std::move(grid);
  memory.field = std::move(field);
  return stats;
}

}  // namespace meniscus::tracker
