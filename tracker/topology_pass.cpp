// Alg. 1's detection and type-1 and type-2 operation stages in order, each timed.
#include "tracker/topology_pass.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "tracker/crossing_materials.hpp"
#include "tracker/material_estimate.hpp"
#include "tracker/region_coupling.hpp"
#include "tracker/sheet_rupture.hpp"
#include "base/stopwatch.hpp"
#include "base/union_find.hpp"
#include "tracker/triangle_bins.hpp"
#include "tracker/volume_ledger.hpp"
#include "tracker/voxelize.hpp"

namespace meniscus::tracker {
namespace {

std::vector<int> flagged(const std::vector<char>& flags) {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(flags.size()); ++i) {
    if (flags[i]) out.push_back(i);
  }
  return out;
}

// Eq. 11 for the invalid nodes: the previous pass's (m, d_S) around each back-traced position,
// with d_S there computed now, from the previous S, for just those stencils.
void estimate_invalid_nodes(MaterialField& field, const SurfaceMesh& mesh, const Srg& grid, const Voxelization& vox, double radius,
                            const std::function<Vec3(const Vec3&)>& back_trace, TopologyMemory& memory,
                            const RegionalLevelSet* rls) {
  const auto identity = [](const Vec3& x) { return x; };
  const std::function<Vec3(const Vec3&)>& trace = back_trace ? back_trace : identity;
  if (memory.grid) {
    std::array<std::vector<char>, Srg::kLevels> wanted;  // per refined level of the previous grid
    for (int l = Srg::kMeshLevel; l < Srg::kLevels; ++l) wanted[l].assign(memory.grid->node_count(l), 0);
    for (int l = 0; l < Srg::kLevels; ++l) {
      for (int i = 0; i < grid.node_count(l); ++i) {
        if (field[l][i].code >= 0) continue;
        const Srg::Stencil st = memory.grid->locate(trace(grid.node_position(l, i)));
        if (st.level < Srg::kMeshLevel) continue;
        for (int n : st.nodes) wanted[st.level][n] = 1;
      }
    }
    for (int l = Srg::kMeshLevel; l < Srg::kLevels; ++l) {
      fill_distances(memory.field, memory.surface.view(mesh), *memory.grid, flagged(wanted[l]), radius, l);
    }
  }
  const PreviousMaterials previous{memory.grid.get(), memory.grid ? &memory.field : nullptr};
  estimate_materials(field, grid, vox, trace, previous, rls);
}

// Exact d_S only where remeshing may read it (Eq. 16): the cells to remesh and two layers
// around them, which covers what growth usually adds; beyond, d is the cap and Eq. 16 falls
// back to the edge midpoint.
void distances_near(MaterialField& field, const SurfaceMesh& mesh, const Srg& grid, double radius,
                    const std::vector<std::vector<Ijk>>& cell_sets) {
  std::vector<char> wanted(grid.node_count(Srg::kMeshLevel), 0);
  for (const auto& cells : cell_sets) {
    for (const Ijk& c : cells) {
      for (int d = 0; d < 6 * 6 * 6; ++d) {
        const int n = grid.find_node(Srg::kMeshLevel, {c[0] + d % 6 - 2, c[1] + d / 6 % 6 - 2, c[2] + d / 36 - 2});
        if (n >= 0) wanted[n] = 1;
      }
    }
  }
  fill_distances(field, mesh.view(), grid, flagged(wanted), radius);
}

// Whether a region holds one of the sorted cells `cells`.
bool holds_any(const std::vector<Ijk>& region, const std::vector<Ijk>& cells) {
  return std::any_of(region.begin(), region.end(),
                     [&](const Ijk& c) { return std::binary_search(cells.begin(), cells.end(), c); });
}

// Exact d_S at the h nodes of type-2 regions' 2h cells and of two layers of 2h cells around
// them (growth), as distances_near does on the 2h nodes. Within `radius` for the regions that
// hold a cell of `coupled` (sorted: the film rule of apply_region_materials reads d_S up to
// 4h); for the others within 2h, as Eq. 16 reads d only within h of S there.
void fine_distances_near(MaterialField& field, const SurfaceMesh& mesh, const Srg& grid, double radius,
                         const std::vector<std::vector<Ijk>>& regions, const std::vector<Ijk>& coupled) {
  if (regions.empty()) return;
  std::array<std::vector<char>, 2> wanted;  // [0]: within radius, [1]: within 2h
  wanted.fill(std::vector<char>(grid.node_count(Srg::kFinest), 0));
  for (const auto& cells : regions) {
    const int near = holds_any(cells, coupled) ? 0 : 1;
    for (const Ijk& c : cells) {
      for (int d = 0; d < 11 * 11 * 11; ++d) {
        const Ijk p{2 * c[0] + d % 11 - 4, 2 * c[1] + d / 11 % 11 - 4, 2 * c[2] + d / 121 - 4};
        if (const int n = grid.find_node(Srg::kFinest, p); n >= 0) wanted[near][n] = 1;
      }
    }
  }
  for (size_t n = 0; n < wanted[0].size(); ++n) wanted[1][n] = wanted[1][n] && !wanted[0][n];
  fill_distances(field, mesh.view(), grid, flagged(wanted[0]), radius, Srg::kFinest);
  fill_distances(field, mesh.view(), grid, flagged(wanted[1]), std::min(radius, 2 * grid.h()), Srg::kFinest);
}

// Splits the marked cells' connected regions: those that hold a cell of `on_h` (sorted: the
// cells of coupled regions or of tangled sheets), and none of `keep_out` (sorted), go on the h
// cells (type-2, §6.1), where the pass's grid has them everywhere; the rest stay in `marked`.
std::vector<std::vector<Ijk>> take_type2(std::vector<Ijk>& marked, const std::vector<Ijk>& on_h, const Srg& grid,
                                         const std::vector<Ijk>& keep_out = {}) {
  std::vector<std::vector<Ijk>> type2;
  if (on_h.empty()) return type2;
  std::vector<Ijk> rest;
  for (auto& region : connected_regions(marked)) {
    const bool fine = std::all_of(region.begin(), region.end(), [&](const Ijk& c) { return grid.has_fine_nodes(c); });
    if (fine && holds_any(region, on_h) && !holds_any(region, keep_out)) {
      type2.push_back(std::move(region));
    } else {
      rest.insert(rest.end(), region.begin(), region.end());
    }
  }
  std::sort(rest.begin(), rest.end());
  marked = std::move(rest);
  return type2;
}

// The region codes (ascending) that the remeshing put into S: at the h nodes of the 2h cells
// type-2 contoured (sorted), and at the 2h corners of the other remeshed cells. A region smaller
// than 2h that no 2h node samples is not in S after type-1, and stays in the RLS.
std::vector<int> contoured_codes(const Srg& grid, const RegionNodes& nodes, const std::vector<Ijk>& remeshed,
                                 const std::vector<Ijk>& type2) {
  std::set<int> codes;
  const auto take = [&](int level, const Ijk& p) {
    const int node = grid.find_node(level, p);
    if (node >= 0 && nodes.value[level][node].code > 0) codes.insert(nodes.value[level][node].code);
  };
  for (const Ijk& c : remeshed) {
    if (std::binary_search(type2.begin(), type2.end(), c)) {
      for (int k = 0; k < 27; ++k) take(Srg::kFinest, fine_node_of_cell(c, k));
    } else {
      for (int k = 0; k < 8; ++k) take(Srg::kMeshLevel, cell_corner(c, k));
    }
  }
  return {codes.begin(), codes.end()};
}

// Contoured into S: the coupled regions leave the RLS (when S was remeshed in all their cells),
// except wrapped regions (§6.2), which stay inside the film S now has around them, and the
// `staying` ones (ascending, keep_regions). Returns how many left.
int absorb_regions(RegionalLevelSet& rls, const Srg& grid, const RegionNodes& nodes, const std::vector<int>& coupled,
                   const std::vector<int>& staying, const std::vector<Ijk>& remeshed, std::vector<Ijk> type2) {
  std::sort(type2.begin(), type2.end());
  const std::vector<int> in_s = contoured_codes(grid, nodes, remeshed, type2);
  std::vector<int> absorbed;
  for (int code : coupled) {
    if (!std::binary_search(in_s.begin(), in_s.end(), code)) continue;
    if (rls.region(code).wrapping >= kFirstLiquid) {
      rls.region(code).attached = false;  // S holds its film now, not its cavity
    } else if (!std::binary_search(staying.begin(), staying.end(), code)) {
      absorbed.push_back(code);
    }
  }
  remove_regions(rls, absorbed);
  return static_cast<int>(absorbed.size());
}

// The staying regions whose S+ the pass made are attached (S holds their cavity); the pass's
// field names their own material again, for whoever reads it after the pass. Returns how many.
int mark_attached(RegionalLevelSet& rls, const std::vector<int>& staying, const SurfaceMesh& mesh, MaterialField& field) {
  std::vector<char> made(staying.size(), 0);
  for (const Triangle& t : mesh.triangles()) {
    if (is_region_surface(t.material)) made[t.material - kRegionSurface] = 1;
  }
  for (size_t j = 0; j < staying.size(); ++j) {
    if (made[j]) rls.region(staying[j]).attached = true;
  }
  for (auto& level : field) {
    for (RlsValue& v : level) {
      if (is_region_surface(v.code)) v.code = rls.region(staying[v.code - kRegionSurface]).material;
    }
  }
  return static_cast<int>(std::count(made.begin(), made.end(), 1));
}

// Whether a region touches (26-neighbourhood) the sorted cells `remeshed`.
bool next_to(const std::vector<Ijk>& region, const std::vector<Ijk>& remeshed) {
  for (const Ijk& c : region) {
    for (int d = 0; d < 27; ++d) {
      const Ijk q{c[0] + d % 3 - 1, c[1] + d / 3 % 3 - 1, c[2] + d / 9 - 1};
      if (std::binary_search(remeshed.begin(), remeshed.end(), q)) return true;
    }
  }
  return false;
}

// Regions that touch (26-neighbourhood) go together, each sorted: the remeshing of one would
// make the other wait for the next pass, and a region that stays in the RLS waits for good.
std::vector<std::vector<Ijk>> merge_touching(std::vector<std::vector<Ijk>> regions) {
  for (auto& r : regions) std::sort(r.begin(), r.end());
  UnionFind sets(static_cast<int>(regions.size()));
  for (size_t i = 0; i < regions.size(); ++i) {
    for (size_t j = i + 1; j < regions.size(); ++j) {
      if (next_to(regions[i], regions[j])) sets.unite(static_cast<int>(i), static_cast<int>(j));
    }
  }
  std::map<int, std::vector<Ijk>> merged;
  for (size_t i = 0; i < regions.size(); ++i) {
    auto& into = merged[sets.find(static_cast<int>(i))];
    into.insert(into.end(), regions[i].begin(), regions[i].end());
  }
  std::vector<std::vector<Ijk>> out;
  for (auto& [root, cells] : merged) {
    std::sort(cells.begin(), cells.end());
    out.push_back(std::move(cells));
  }
  return out;
}

// The flood-filled regions of some seed cells, each with the number of seeds it holds.
std::vector<std::pair<std::vector<Ijk>, int>> seeded_regions(const Srg& grid, const Voxelization& vox,
                                                             const std::vector<Ijk>& seeds) {
  const std::set<Ijk> seed_set(seeds.begin(), seeds.end());
  std::vector<std::pair<std::vector<Ijk>, int>> out;
  for (auto& region : connected_regions(grow_to_simple_faces(grid, vox, seeds))) {
    int n = 0;
    for (const Ijk& c : region) n += seed_set.count(c);
    out.emplace_back(std::move(region), n);
  }
  return out;
}

// Moves what a remeshing recorded it erased (RemeshOptions::record_erased) into `into`.
void take_erased(RemeshStats& from, RemeshStats& into) {
  for (const auto& [m, dv] : from.volume_change) into.volume_change[m] += dv;
  into.erased.insert(into.erased.end(), from.erased.begin(), from.erased.end());
  from.volume_change.clear();
  from.erased.clear();
}

// Seeded regions (necks, thin sheets) one by one, each with a limit on its size: a neck's
// region stays small (its thin cells and the layers where it flares out), while from the rim of
// a sheet thinner than a cell the region runs through the sheet, or from a sheet into thick
// liquid, which contouring on the 2h cells would erase. Regions next to what was just remeshed
// wait for the next pass (the voxelization there is out of date). `done` sees each attempt.
template <typename Done>
void remesh_seeded(SurfaceMesh& mesh, const Srg& grid, const Voxelization& vox, const MaterialField& field,
                   const std::vector<std::pair<std::vector<Ijk>, int>>& regions, RemeshOptions limited,
                   double region_limit, TriangleBins& bins, TopologyStats& stats, Done&& done) {
  for (const auto& [region, n] : regions) {
    if (n == 0 || next_to(region, stats.remesh.region)) continue;
    limited.max_cells = static_cast<int>(region_limit * n);
    if (static_cast<int>(region.size()) > limited.max_cells) {
      ++stats.remesh.skipped;
      continue;
    }
    RemeshStats r = remesh_cells(mesh, grid, vox, field, region, limited, &bins);
    done(r, n);
    r.volume_change.clear();
    r.erased.clear();
    stats.remesh += r;
  }
}

void remesh_necks(SurfaceMesh& mesh, const Srg& grid, const Voxelization& vox, const MaterialField& field,
                  const std::vector<std::pair<std::vector<Ijk>, int>>& necks, const TopologyOptions& options,
                  TriangleBins& bins, TopologyStats& stats, RemeshStats& erased) {
  remesh_seeded(mesh, grid, vox, field, necks, options.remesh, options.neck_region_limit, bins, stats,
                [&](RemeshStats& r, int n) {
                  take_erased(r, erased);
                  if (!r.skipped) {
                    stats.thin_necks += n;
                    ++stats.regions;
                  }
                });
}

// Thin sheets, after everything else: remeshing erases them, and what each material lost
// becomes droplets.
void rupture_sheets(SurfaceMesh& mesh, const Srg& grid, const Voxelization& vox, const MaterialField& field,
                    const std::vector<std::pair<std::vector<Ijk>, int>>& sheets, const TopologyOptions& options,
                    TriangleBins& bins, TopologyStats& stats, std::vector<RemovedPiece>& droplets) {
  RemeshOptions erase = options.remesh;  // with its volume limit, so that no rupture takes a body
  erase.record_erased = true;
  const MarkedCells lattice(grid.origin(), grid.spacing(Srg::kMeshLevel));
  remesh_seeded(mesh, grid, vox, field, sheets, erase, options.neck_region_limit, bins, stats,
                [&](RemeshStats& r, int) {
                  if (r.region.empty()) return;  // not spliced
                  ++stats.ruptured_sheets;
                  for (const RemovedPiece& d : rupture_droplets(r, lattice)) {
                    stats.ruptured_volume += d.volume;
                    droplets.push_back(d);
                  }
                });
}

// The SRG of a pass: S (and the regions) padded by the band, refined around them, and to h in
// the background cells `fine`; its origin on a multiple of 4h, so that the lattice stays where
// it was from pass to pass.
std::unique_ptr<Srg> pass_grid(const SurfaceMesh& mesh, const RegionalLevelSet* rls, double band, double h,
                               const std::vector<int>& fine) {
  Aabb domain = mesh.bounds();
  if (rls) domain.extend(region_bounds(*rls));
  const double pad = (band + 8.0) * h;
  domain.min -= Vec3::Constant(pad);
  domain.max += Vec3::Constant(pad);
  for (int a = 0; a < 3; ++a) domain.min[a] = 4 * h * std::floor(domain.min[a] / (4 * h));
  auto grid = std::make_unique<Srg>(domain, h);
  std::vector<std::uint8_t> levels = mesh_band_levels(mesh, *grid, band, {});
  if (rls) levels = region_band_levels(*rls, *grid, std::move(levels));
  for (const int c : fine) levels[c] = Srg::kFinest;
  grid->refine(levels);
  return grid;
}

// What a pass detects on its grid (§5): the voxelization, the node samples with the invalid
// ones estimated, the cell test, and its marked cells with the crossings joined.
struct Detection {
  std::unique_ptr<Srg> grid;
  Voxelization vox;
  MaterialField field;
  CellTestResult test;
  std::vector<Ijk> marked;
};

// More cells join the marked ones, and the flood fill takes the union to simple faces again.
void join(std::vector<Ijk>& marked, const std::vector<Ijk>& cells, const Srg& grid, const Voxelization& vox) {
  if (cells.empty()) return;
  marked.insert(marked.end(), cells.begin(), cells.end());
  marked = grow_to_simple_faces(grid, vox, marked);
}

// With `previous` (a detection on a grid that refines only some of its 2h cells to h more),
// the 2h and coarser levels, and the cell test on them, are taken from it.
Detection detect(const SurfaceMesh& mesh, double h, const TopologyOptions& options,
                 const std::function<Vec3(const Vec3&)>& back_trace, TopologyMemory& memory, const RegionalLevelSet* rls,
                 const std::vector<int>& fine, TopologyStats& stats, Stopwatch& clock, Detection* previous = nullptr) {
  Detection d;
  d.grid = pass_grid(mesh, rls, options.band, h, fine);
  d.vox = voxelize(mesh, *d.grid, previous ? Srg::kFinest : 0);
  if (previous) {
    for (int l = 0; l < Srg::kFinest; ++l) {
      d.vox.states[l] = std::move(previous->vox.states[l]);
      d.vox.start[l] = std::move(previous->vox.start[l]);
      d.vox.crossings[l] = std::move(previous->vox.crossings[l]);
      d.vox.line_states[l] = std::move(previous->vox.line_states[l]);
    }
  }
  stats.voxelize_seconds += clock.lap();
  const double radius = 4.0 * h;
  d.field = material_field(mesh, *d.grid, d.vox, radius, /*distances=*/false);
  stats.distance_seconds += clock.lap();
  stats.invalid_nodes = stats.overlap_nodes = stats.self_intersecting_nodes = 0;
  for (const RlsValue& v : d.field[Srg::kMeshLevel]) stats.invalid_nodes += v.code < 0;
  for (const NodeState& n : d.vox.states[Srg::kMeshLevel]) {
    stats.overlap_nodes += n.kind == NodeState::Kind::intra_intersecting;
    stats.self_intersecting_nodes += n.kind == NodeState::Kind::self_intersecting;
  }
  // Invalid h nodes too (around regions): an overlap thinner than 2h leaves the 2h nodes valid.
  const bool invalid_fine = std::any_of(d.field[Srg::kFinest].begin(), d.field[Srg::kFinest].end(),
                                        [](const RlsValue& v) { return v.code < 0; });
  if (stats.invalid_nodes > 0 || invalid_fine) {
    estimate_invalid_nodes(d.field, mesh, *d.grid, d.vox, radius, back_trace, memory, rls);
  }
  stats.estimate_seconds += clock.lap();
  if (previous) {
    d.test = std::move(previous->test);
    d.marked = std::move(previous->marked);
    return d;
  }
  d.test = cell_test(*d.grid, d.vox);
  for (const auto& r : d.test.regions) d.marked.insert(d.marked.end(), r.begin(), r.end());
  if (options.mark_crossings) {
    const std::vector<Ijk> crossings =
        crossing_material_cells(mesh, MarkedCells(d.grid->origin(), d.grid->spacing(Srg::kMeshLevel)));
    stats.crossing_cells = static_cast<int>(crossings.size());
    join(d.marked, crossings, *d.grid, d.vox);
  }
  stats.cell_test_seconds += clock.lap();
  return d;
}

// Whether no 2h node within `reach` nodes of the cell is outside every liquid.
bool away_from_air(const Detection& d, const Ijk& c, int reach) {
  for (int z = -reach; z <= reach + 1; ++z) {
    for (int y = -reach; y <= reach + 1; ++y) {
      for (int x = -reach; x <= reach + 1; ++x) {
        const int node = d.grid->find_node(Srg::kMeshLevel, {c[0] + x, c[1] + y, c[2] + z});
        if (node >= 0 && d.vox.states[Srg::kMeshLevel][node].kind == NodeState::Kind::empty) return false;
      }
    }
  }
  return true;
}

// The background cells (and their neighbours in the band) of the marked regions that hold one
// of `cells` (sorted) and lack h cells somewhere, ascending: the pass's grid must refine them
// to contour those regions on the h cells.
std::vector<int> cells_to_refine(const Detection& d, const std::vector<std::vector<Ijk>>& regions,
                                 const std::vector<Ijk>& cells) {
  const Ijk n = d.grid->cells();
  std::set<int> wanted;
  for (const auto& region : regions) {
    if (!holds_any(region, cells)) continue;
    for (const Ijk& c : region) {
      if (d.grid->has_fine_nodes(c)) continue;
      for (int k = 0; k < 27; ++k) {
        const Ijk q{c[0] / 2 + k % 3 - 1, c[1] / 2 + k / 3 % 3 - 1, c[2] / 2 + k / 9 - 1};
        // Only cells in the band: so the 2h level, and the cell test on it, stays as it is.
        if (q[0] >= 0 && q[1] >= 0 && q[2] >= 0 && q[0] < n[0] && q[1] < n[1] && q[2] < n[2] &&
            d.grid->cell_level(d.grid->cell_index(q)) >= Srg::kMeshLevel) {
          wanted.insert(d.grid->cell_index(q));
        }
      }
    }
  }
  return {wanted.begin(), wanted.end()};
}

// Tangled interior sheets (§3.2) in the marked regions (only there do they change how S is
// contoured), and without near_air only in those away from air (§3.2): their 2h cells
// (sorted), and in `fine` the background cells (and their neighbours) of the regions that hold
// one and lack h cells, which the pass's grid must refine to contour them on the h cells.
std::vector<Ijk> tangled_cells(const SurfaceMesh& mesh, double h, const TangledSheetOptions& options,
                               const Detection& d, TopologyStats& stats, std::vector<int>& fine) {
  const MarkedCells lattice(d.grid->origin(), d.grid->spacing(Srg::kMeshLevel));
  const int reach = static_cast<int>(std::ceil(options.reach / 2));  // in 2h nodes
  std::vector<std::vector<Ijk>> regions;
  std::vector<Ijk> candidates;  // the cells of those regions, sorted
  for (auto& region : connected_regions(d.marked)) {
    if (!options.near_air &&
        !std::all_of(region.begin(), region.end(), [&](const Ijk& c) { return away_from_air(d, c, reach); })) {
      continue;
    }
    candidates.insert(candidates.end(), region.begin(), region.end());
    regions.push_back(std::move(region));
  }
  if (regions.empty()) return {};
  std::sort(candidates.begin(), candidates.end());
  std::vector<char> among(mesh.vertex_count(), 0);
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    among[v] = std::binary_search(candidates.begin(), candidates.end(), lattice.cell_of(mesh.positions()[v]));
  }
  const auto sheets = tangled_sheets(mesh, h, options, &among);
  for (const auto& sheet : sheets) stats.tangled_vertices += static_cast<int>(sheet.size());
  std::vector<Ijk> cells = sheet_cells(mesh, sheets, lattice);
  stats.tangled_cells = static_cast<int>(cells.size());
  fine = cells_to_refine(d, regions, cells);
  return cells;
}

// The cell test with RLS (§5.3): the regions that meet S and their cells, joined to the marked
// ones, with `nodes` the regions sampled on the pass's grid. Regions that stay are contoured on
// the h cells or not at all: where the flood fill took their marked region past the grid's h
// cells (beyond `fine`, the cells refined already), the grid gets them and the pass detects again.
Coupling couple_to_s(Detection& d, std::optional<RegionNodes>& nodes, const SurfaceMesh& mesh, double h,
                     const TopologyOptions& options, const std::function<Vec3(const Vec3&)>& back_trace,
                     TopologyMemory& memory, const RegionalLevelSet& rls, const std::vector<int>& fine,
                     TopologyStats& stats, Stopwatch& clock) {
  Coupling coupling;
  const auto couple = [&] {
    nodes = sample_regions(rls, *d.grid);
    coupling = couple_regions(*d.grid, d.vox, *nodes, options.type2_on_h);
    join(d.marked, coupling.cells, *d.grid, d.vox);
  };
  couple();
  if (options.keep_regions && options.type2_on_h && !coupling.cells.empty()) {
    std::vector<int> more = cells_to_refine(d, connected_regions(d.marked), coupling.cells);
    if (!more.empty()) {
      more.insert(more.end(), fine.begin(), fine.end());
      std::sort(more.begin(), more.end());
      more.erase(std::unique(more.begin(), more.end()), more.end());
      d = detect(mesh, h, options, back_trace, memory, &rls, more, stats, clock, &d);
      couple();
    }
  }
  stats.coupled_regions = static_cast<int>(coupling.regions.size());
  stats.coupled_cells = static_cast<int>(coupling.cells.size());
  return coupling;
}

// The marked cells in one remesh; if that took too much of a material, region by region.
RemeshStats remesh_marked(SurfaceMesh& mesh, const Srg& grid, const Voxelization& vox, const MaterialField& field,
                          const std::vector<Ijk>& marked, const RemeshOptions& options, TriangleBins& bins) {
  RemeshStats all = remesh_cells(mesh, grid, vox, field, marked, options, &bins);
  if (!all.refused) return all;
  // The others go on their own, each on S as the ones before left it (those next to a
  // remeshed one wait for the next pass).
  RemeshStats each;
  for (const auto& region : connected_regions(marked)) {
    if (!next_to(region, each.region)) each += remesh_cells(mesh, grid, vox, field, region, options, &bins);
  }
  return each;
}

// Type-2 first, region by region on the h cells (one next to another just remeshed waits for
// the next pass, as the voxelization there is out of date, and its regions stay in the RLS),
// those of coupled regions, then those of tangled sheets; the type-1 cells are other connected
// regions, remeshed after them, with the tangled sheets' regions whose h cells were reverted.
// Returns whether every coupled region's cells were remeshed; `type2_done` gets the 2h cells
// type-2 contoured.
bool remesh_type2_then_type1(SurfaceMesh& mesh, const Srg& grid, const Voxelization& vox, const MaterialField& field,
                             const std::vector<std::vector<Ijk>>& type2, std::vector<Ijk> marked,
                             const Coupling& coupling, const RemeshOptions& options, TriangleBins& bins,
                             TopologyStats& stats, RemeshStats& erased, std::vector<Ijk>& type2_done) {
  bool contoured = !coupling.regions.empty();
  RemeshOptions fine = options;
  fine.level = Srg::kFinest;
  std::vector<Ijk> fallen;  // sorted: regions of tangled sheets reverted on h, for the 2h cells
  for (const auto& region : type2) {
    const bool couples = holds_any(region, coupling.cells);  // else a tangled sheet's
    if (next_to(region, stats.remesh.region) || next_to(region, fallen)) {
      contoured = contoured && !couples;
      continue;
    }
    RemeshStats r = remesh_cells(mesh, grid, vox, field, level_cells_of(region), fine, &bins);
    if (r.reverted && !couples) {  // S is as it was: the sheet's cells go on the 2h cells
      marked.insert(marked.end(), region.begin(), region.end());
      fallen.insert(fallen.end(), region.begin(), region.end());
      std::sort(fallen.begin(), fallen.end());
      ++stats.tangled_fallbacks;
      continue;
    }
    if (!couples) stats.tangled_type2_cells += static_cast<int>(r.region.size());
    // What the liquids around a coupled region give up is its place (its cavity, or what it
    // now holds as it joins S), not liquid erased.
    if (couples) {
      r.volume_change.clear();
      r.erased.clear();
    } else {
      take_erased(r, erased);
    }
    contoured = contoured && (!couples || !r.region.empty());
    stats.type2_cells += static_cast<int>(r.region.size());
    type2_done.insert(type2_done.end(), r.region.begin(), r.region.end());
    stats.remesh += r;
  }
  if (!marked.empty()) {
    std::sort(marked.begin(), marked.end());
    RemeshStats r = remesh_marked(mesh, grid, vox, field, marked, options, bins);
    take_erased(r, erased);
    // Coupled regions that type-1 contours (where the grid has no h cells, or type2_on_h is off).
    const bool holds_coupled = std::any_of(marked.begin(), marked.end(), [&](const Ijk& c) {
      return std::binary_search(coupling.cells.begin(), coupling.cells.end(), c);
    });
    if (holds_coupled) contoured = contoured && r.cells > 0 && !r.reverted && !r.skipped && !r.refused;
    stats.remesh += r;
  }
  return contoured;
}

}  // namespace


SurfaceView KeptSurface::view(const SurfaceMesh& now) const {
  return {has_positions ? std::span<const Vec3>(positions) : std::span<const Vec3>(now.positions()),
          has_triangles ? std::span<const Triangle>(triangles) : std::span<const Triangle>(now.triangles())};
}

void KeptSurface::keep(SurfaceMesh&& replaced) {
  if (has_positions && has_triangles) return;
  auto [p, t] = std::move(replaced).release();
  if (!has_positions) positions = std::move(p);
  if (!has_triangles) triangles = std::move(t);
  has_positions = has_triangles = true;
}

void KeptSurface::forget() {
  has_positions = has_triangles = false;
  std::vector<Triangle>().swap(triangles);
}

TopologyStats& TopologyStats::operator+=(const TopologyStats& o) {
  voxelize_seconds += o.voxelize_seconds;
  distance_seconds += o.distance_seconds;
  estimate_seconds += o.estimate_seconds;
  cell_test_seconds += o.cell_test_seconds;
  remesh_seconds += o.remesh_seconds;
  bookkeeping_seconds += o.bookkeeping_seconds;
  cells_tested += o.cells_tested;
  complex_cells += o.complex_cells;
  coupled_regions += o.coupled_regions;
  absorbed_regions += o.absorbed_regions;
  coupled_cells += o.coupled_cells;
  type2_cells += o.type2_cells;
  crossing_cells += o.crossing_cells;
  ruptured_sheets += o.ruptured_sheets;
  thin_sheet_cells += o.thin_sheet_cells;
  ruptured_volume += o.ruptured_volume;
  shed_volume += o.shed_volume;
  tangled_vertices += o.tangled_vertices;
  tangled_cells += o.tangled_cells;
  tangled_type2_cells += o.tangled_type2_cells;
  tangled_fallbacks += o.tangled_fallbacks;
  staying_regions += o.staying_regions;
  thin_necks += o.thin_necks;
  regions += o.regions;
  invalid_nodes += o.invalid_nodes;
  overlap_nodes += o.overlap_nodes;
  self_intersecting_nodes += o.self_intersecting_nodes;
  ridging_edges += o.ridging_edges;
  ditching_edges += o.ditching_edges;
  remesh += o.remesh;
  return *this;
}

std::vector<std::pair<std::string, double>> TopologyStats::fields() const {
  // The order is the one stats.jsonl has had since each key was added; readers may rely on it.
  return {{"voxelize_seconds", voxelize_seconds}, {"estimate_seconds", estimate_seconds},
          {"cell_test_seconds", cell_test_seconds}, {"remesh_seconds", remesh_seconds},
          {"cells_tested", cells_tested}, {"complex_cells", complex_cells},
          {"regions", regions}, {"invalid_nodes", invalid_nodes}, {"thin_necks", thin_necks},
          {"distance_seconds", distance_seconds}, {"skipped_regions", remesh.skipped},
          {"cells_remeshed", remesh.cells}, {"fraction_remeshed", fraction_remeshed()},
          {"growth_rounds", remesh.growth_rounds}, {"holes_filled", remesh.holes_filled},
          {"reverted", remesh.reverted ? 1.0 : 0.0}, {"bookkeeping_seconds", bookkeeping_seconds},
          {"overlap_nodes", overlap_nodes}, {"self_intersecting_nodes", self_intersecting_nodes},
          {"refused_regions", remesh.refused}, {"coupled_regions", coupled_regions},
          {"absorbed_regions", absorbed_regions}, {"coupled_cells", coupled_cells},
          {"ruptured_sheets", ruptured_sheets}, {"thin_sheet_cells", thin_sheet_cells},
          {"ruptured_volume", ruptured_volume}, {"crossing_cells", crossing_cells},
          {"shed_volume", shed_volume}, {"type2_cells", type2_cells}, {"tangled_vertices", tangled_vertices},
          {"tangled_cells", tangled_cells}, {"tangled_type2_cells", tangled_type2_cells},
          {"tangled_fallbacks", tangled_fallbacks}, {"staying_regions", staying_regions}};
}

TopologyStats resolve_topology(SurfaceMesh& mesh, double h, const TopologyOptions& options,
                               const std::function<Vec3(const Vec3&)>& back_trace, TopologyMemory& memory,
                               RegionalLevelSet* rls, std::vector<RemovedPiece>* droplets) {
  TopologyStats stats;
  if (mesh.triangle_count() == 0) return stats;
  Stopwatch clock;
  if (rls && rls->region_count() <= 1) rls = nullptr;
  Detection d = detect(mesh, h, options, back_trace, memory, rls, {}, stats, clock);
  std::vector<Ijk> tangled;  // 2h cells of tangled interior sheets, sorted
  std::vector<int> fine;     // background cells the grid refines to h beyond its band's
  if (options.tangled_on_h && !d.marked.empty()) {
    tangled = tangled_cells(mesh, h, options.tangled, d, stats, fine);
    stats.cell_test_seconds += clock.lap();
    // Again on a grid with h cells there, its 2h level as it was.
    if (!fine.empty()) d = detect(mesh, h, options, back_trace, memory, rls, fine, stats, clock, &d);
  }
  std::unique_ptr<Srg>& grid = d.grid;
  const Voxelization& vox = d.vox;
  MaterialField& field = d.field;
  const CellTestResult& test = d.test;
  std::vector<Ijk>& marked = d.marked;
  const double radius = 4.0 * h;
  // The cell test with RLS (§5.3): the cells of regions that meet S.
  std::optional<RegionNodes> region_nodes;
  Coupling coupling;
  if (rls) {
    coupling = couple_to_s(d, region_nodes, mesh, h, options, back_trace, memory, *rls, fine, stats, clock);
  }
  std::vector<std::pair<std::vector<Ijk>, int>> necks;  // flood-filled region, thin cells in it
  if (options.split_thin_necks) necks = seeded_regions(*grid, vox, thin_neck_cells(mesh, *grid, vox));
  std::vector<std::pair<std::vector<Ijk>, int>> sheets;  // flood-filled region, thin cells in it
  if (options.rupture_thickness > 0 && droplets) {
    const MarkedCells lattice(grid->origin(), grid->spacing(Srg::kMeshLevel));
    const std::vector<Ijk> thin = thin_sheet_cells(mesh, lattice, options.rupture_thickness * h);
    stats.thin_sheet_cells = static_cast<int>(thin.size());
    sheets = seeded_regions(*grid, vox, thin);
  }
  stats.cells_tested = test.cells_tested;
  stats.complex_cells = static_cast<int>(test.complex_cells.size());
  stats.regions = static_cast<int>(test.regions.size());
  stats.ridging_edges = test.ridging_edges;
  stats.ditching_edges = test.ditching_edges;
  stats.cell_test_seconds += clock.lap();

  std::vector<std::vector<Ijk>> type2 =
      options.type2_on_h ? take_type2(marked, coupling.cells, *grid) : std::vector<std::vector<Ijk>>{};
  // Without type2_on_h, the coupled regions' cells stay on the 2h cells, tangled or not.
  for (auto& region : take_type2(marked, tangled, *grid, options.type2_on_h ? std::vector<Ijk>{} : coupling.cells)) {
    type2.push_back(std::move(region));
  }
  type2 = merge_touching(std::move(type2));
  std::vector<int> staying;  // regions contoured as S+ that stay in the RLS
  if (rls && options.keep_regions && options.type2_on_h) {
    staying = staying_regions(*rls, coupling, *region_nodes, field, type2, marked, *grid);
  }
  std::vector<std::vector<Ijk>> to_remesh = {marked};
  for (const auto& [region, n] : necks) to_remesh.push_back(region);
  for (const auto& [region, n] : sheets) to_remesh.push_back(region);
  to_remesh.insert(to_remesh.end(), type2.begin(), type2.end());
  distances_near(field, mesh, *grid, radius, to_remesh);
  // d_S up to 4h only where a film may rupture (the film rule of apply_region_materials).
  const bool films = std::any_of(coupling.regions.begin(), coupling.regions.end(),
                                 [&](int code) { return rls->region(code).film >= kFirstLiquid; });
  fine_distances_near(field, mesh, *grid, radius, type2, films ? coupling.cells : std::vector<Ijk>{});
  if (!coupling.regions.empty()) apply_region_materials(field, *rls, *region_nodes, coupling, *grid, staying);
  stats.distance_seconds += clock.lap();
  std::optional<TriangleBins> bins;
  std::map<MaterialId, double> volumes;  // before remeshing, for the volume limit
  bool contoured = false;                // the coupled regions' cells were remeshed
  std::vector<Ijk> type2_done;           // the 2h cells whose h cells type-2 contoured
  if (!marked.empty() || !type2.empty() || !necks.empty() || !sheets.empty()) {
    // Room for what the splices add, so that no splice copies S to grow it.
    mesh.reserve(mesh.vertex_count() + mesh.vertex_count() / 8 + 1024,
                 mesh.triangle_count() + mesh.triangle_count() / 8 + 1024);
    bins.emplace(mesh, MarkedCells(grid->origin(), grid->spacing(Srg::kMeshLevel)));
    volumes = material_volumes(mesh);
    stats.bookkeeping_seconds += clock.lap();
    TopologyOptions limited = options;
    limited.remesh.volumes = &volumes;
    limited.remesh.record_erased = options.shed_erased > 0 && droplets;
    if (!staying.empty()) limited.remesh.region_distance = &region_nodes->value;
    RemeshStats erased;  // what the marked cells', the type-2 regions' and the necks' remeshing took
    contoured = remesh_type2_then_type1(mesh, *grid, vox, field, type2, marked, coupling, limited.remesh, *bins,
                                        stats, erased, type2_done);
    remesh_necks(mesh, *grid, vox, field, necks, limited, *bins, stats, erased);
    if (limited.remesh.record_erased) {
      for (const RemovedPiece& d : erased_droplets(erased, stats.remesh.region, *grid, vox, volumes, options.shed_erased)) {
        stats.shed_volume += d.volume;
        droplets->push_back(d);
      }
    }
    if (!sheets.empty()) rupture_sheets(mesh, *grid, vox, field, sheets, limited, *bins, stats, *droplets);
  }
  if (!coupling.regions.empty() && contoured) {
    stats.absorbed_regions =
        absorb_regions(*rls, *grid, *region_nodes, coupling.regions, staying, stats.remesh.region, type2_done);
  }
  memory.coupled_regions = coupling.regions;
  memory.region_surfaces = staying;

  if (!staying.empty()) stats.staying_regions = mark_attached(*rls, staying, mesh, field);
  stats.remesh_seconds = clock.lap();
  if (stats.remesh.cells > 0) mesh.remove_unused_vertices();
  stats.bookkeeping_seconds += clock.lap();
  memory.grid = std::move(grid);
  memory.field = std::move(field);
  memory.surface.forget();
  return stats;
}

}  // namespace meniscus::tracker
