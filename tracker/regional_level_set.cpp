// RLS field on the SRG: initialisation from implicit regions, sampling, band refinement.
#include "tracker/regional_level_set.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "base/check.hpp"
#include "tracker/triangle_grid.hpp"
#include "tracker/voxelize.hpp"

namespace meniscus::tracker {

RegionalLevelSet::RegionalLevelSet(const Aabb& domain, double h, RlsBandOptions options)
    : grid_(domain, h), options_(options) {
  regions_.push_back({kAir, {}});  // the ether
  for (int l = 0; l < Srg::kLevels; ++l) values_[l].assign(grid_.node_count(l), {0, 1e30});
}

int RegionalLevelSet::add_region(MaterialId m) {
  regions_.push_back({m, {}});
  return region_count() - 1;
}

void RegionalLevelSet::assign(Srg grid, LevelValues values) {
  for (int l = 0; l < Srg::kLevels; ++l) {
    MENISCUS_CHECK(static_cast<int>(values[l].size()) == grid.node_count(l), "values do not fit the grid");
  }
  grid_ = std::move(grid);
  values_ = std::move(values);
  close_at_walls(grid_, values_);
}

namespace {

RlsValue evaluate(const std::vector<ImplicitRegion>& shapes, const Vec3& x) {
  int code = 0;
  double d = std::numeric_limits<double>::infinity();
  for (const auto& s : shapes) {
    const double phi = s.sdf(x);
    if (phi < 0) code = s.code;
    d = std::min(d, std::abs(phi));
  }
  return {code, d};
}

void fill_levels(const Srg& grid, const std::vector<ImplicitRegion>& shapes,
                 RegionalLevelSet::LevelValues& values) {
  for (int l = 0; l < Srg::kLevels; ++l) {
    values[l].resize(grid.node_count(l));
    tbb::parallel_for(0, grid.node_count(l), [&](int i) {
      values[l][i] = evaluate(shapes, grid.node_position(l, i));
    });
  }
}

// Marks the background cells that a triangle's band of half-width `reach` touches.
void mark_band_cells(const Srg& grid, const MaterialMesh& mesh, double reach, std::vector<std::uint8_t>& seed) {
  for (const auto& t : mesh.triangles) {
    Aabb b;
    for (int v : t) b.extend(mesh.positions[v]);
    const Ijk lo = grid.cell_of(b.min - Vec3::Constant(reach)), hi = grid.cell_of(b.max + Vec3::Constant(reach));
    for (int z = lo[2]; z <= hi[2]; ++z) {
      for (int y = lo[1]; y <= hi[1]; ++y) {
        for (int x = lo[0]; x <= hi[0]; ++x) seed[grid.cell_index({x, y, z})] = 1;
      }
    }
  }
}

// A closed mesh's region on every node: `code` inside (by voxelization, §5.1), d lowered to the
// exact distance to the mesh within `radius`; with `offset`, the interface moved that far out
// (in, when negative) along the distance.
void stamp_mesh(const Srg& grid, int code, const MaterialMesh& mesh, double radius, double offset,
                RegionalLevelSet::LevelValues& values) {
  SurfaceMesh s;
  MaterialMesh labelled = mesh;
  labelled.material = kFirstLiquid;
  s.append(labelled);
  const Voxelization vox = voxelize(s, grid);
  const TriangleGrid bins(mesh.positions, mesh.triangles, 2 * grid.h());
  for (int l = 0; l < Srg::kLevels; ++l) {
    tbb::parallel_for(0, grid.node_count(l), [&](int i) {
      RlsValue& v = values[l][i];
      const bool inside = vox.states[l][i].kind == NodeState::Kind::inside;
      const double d = bins.distance(grid.node_position(l, i), radius);
      if (d >= radius) {  // far from the mesh: the offset does not reach here
        if (inside) v.code = code;
        v.d = std::min(v.d, static_cast<float>(radius));
        return;
      }
      const double phi = (inside ? -d : d) - offset;
      if (phi < 0) {
        v.code = code;
      } else if (inside) {
        v.code = 0;
      }
      v.d = std::min(v.d, static_cast<float>(std::abs(phi)));
    });
  }
}

// Whether background cell c may hold a point within `reach` of an interface (or its nodes
// carry different codes). Every point of a cell lies within half a diagonal of one of its
// nodes at its level, so a cell at the finest level is tested on all its nodes (the band is as
// thin as its cells allow) and a background cell on its corners. A cell between the two (the
// ring around the band) is tested as a finest cell would be, on its nodes' distances
// interpolated at the finest nodes' places: with its own, coarser rule a ring cell would join
// the band on one step and leave it on the next. Trilinear interpolation of a distance
// underestimates it at ridges, so this errs on the side of the band. Only the cell's own nodes
// are read: no pass over fine nodes of unrefined space.
bool may_reach_interface(const Srg& grid, const RegionalLevelSet::LevelValues& values, int c, double reach) {
  const Ijk cc = grid.cell_coord(c);
  const int l = grid.cell_level(c), k = 1 << l, m = k + 1;
  constexpr int kMost = (1 << Srg::kFinest) + 1;
  std::array<float, kMost * kMost * kMost> d;
  int code = -1;
  float lo = std::numeric_limits<float>::max();
  for (int z = 0; z <= k; ++z) {
    for (int y = 0; y <= k; ++y) {
      for (int x = 0; x <= k; ++x) {
        const RlsValue v = values[l][grid.find_node(l, {cc[0] * k + x, cc[1] * k + y, cc[2] * k + z})];
        if (code >= 0 && v.code != code) return true;
        code = v.code;
        d[(z * m + y) * m + x] = v.d;
        lo = std::min(lo, v.d);
      }
    }
  }
  const double half_diagonal = 0.5 * std::sqrt(3.0);
  if (lo >= reach + half_diagonal * grid.spacing(l)) return false;
  if (l == 0 || l == Srg::kFinest) return true;
  const int s = 1 << (Srg::kFinest - l);  // finest nodes per edge of a level-l cell
  const double limit = reach + half_diagonal * grid.h();
  for (int z = 0; z <= k * s; ++z) {
    for (int y = 0; y <= k * s; ++y) {
      for (int x = 0; x <= k * s; ++x) {
        const int f[3] = {x, y, z};
        int b[3];
        double t[3];
        for (int a = 0; a < 3; ++a) {
          b[a] = std::min(f[a] / s, k - 1);
          t[a] = double(f[a] - b[a] * s) / s;
        }
        double sum = 0;
        for (int corner = 0; corner < 8; ++corner) {
          const int dx = corner & 1, dy = corner >> 1 & 1, dz = corner >> 2 & 1;
          sum += (dx ? t[0] : 1 - t[0]) * (dy ? t[1] : 1 - t[1]) * (dz ? t[2] : 1 - t[2]) *
                 d[((b[2] + dz) * m + b[1] + dy) * m + b[0] + dx];
        }
        if (sum < limit) return true;
      }
    }
  }
  return false;
}

}  // namespace

void RegionalLevelSet::initialize(const std::vector<ImplicitRegion>& shapes) { initialize(shapes, {}); }

void RegionalLevelSet::initialize(const std::vector<ImplicitRegion>& shapes, const std::vector<MeshRegion>& meshes) {
  for (const auto& s : shapes) MENISCUS_CHECK(s.code > 0 && s.code < region_count(), "unknown region code");
  for (const auto& m : meshes) MENISCUS_CHECK(m.code > 0 && m.code < region_count(), "unknown region code");
  // Coarse values first, to find the band; then refine and evaluate every level exactly, and
  // once more from the fine values, which thin the band to the cells that need it.
  grid_.refine(std::vector<std::uint8_t>(grid_.cell_count(), 0));
  const double H = grid_.spacing(0), reach = options_.band * grid_.h() + 0.5 * std::sqrt(3.0) * H;
  for (int round = 0; round < 2; ++round) {
    fill_levels(grid_, shapes, values_);
    close_at_walls(grid_, values_);  // the walls' caps are interfaces of the band too
    std::vector<std::uint8_t> seed = band_seed(grid_, values_, options_.band, 0.0);
    for (const auto& m : meshes) mark_band_cells(grid_, m.mesh, reach, seed);
    grid_.refine(dilate(grid_, seed, 0));
  }
  fill_levels(grid_, shapes, values_);
  // Mesh distances are exact within `radius`, beyond the band test's reach (so the band found
  // from these values is the true one); farther they are only "at least radius".
  const double radius = reach + H;
  if (!meshes.empty()) {
    for (auto& level : values_) {
      for (RlsValue& v : level) v.d = std::min(v.d, static_cast<float>(radius));
    }
  }
  for (const auto& m : meshes) stamp_mesh(grid_, m.code, m.mesh, radius, 0.0, values_);
  close_at_walls(grid_, values_);
}

int RegionalLevelSet::add_mesh_region(MaterialId material, const MaterialMesh& mesh, double offset) {
  const int code = add_region(material);
  const double H = grid_.spacing(0), reach = options_.band * grid_.h() + 0.5 * std::sqrt(3.0) * H;
  std::vector<std::uint8_t> seed(grid_.cell_count(), 0);
  mark_band_cells(grid_, mesh, reach, seed);
  std::vector<std::uint8_t> levels = dilate(grid_, seed, 0);
  for (int c = 0; c < grid_.cell_count(); ++c) levels[c] = std::max(levels[c], grid_.cell_levels()[c]);
  // The old field on the refined grid: nodes it had keep their values, new ones interpolate it.
  Srg grid = grid_;
  grid.refine(levels);
  LevelValues values;
  for (int l = 0; l < Srg::kLevels; ++l) {
    values[l].resize(grid.node_count(l));
    tbb::parallel_for(0, grid.node_count(l), [&](int i) { values[l][i] = sample(grid.node_position(l, i)); });
  }
  stamp_mesh(grid, code, mesh, reach + H, offset, values);
  restrict_to_coarse(grid, values);
  assign(std::move(grid), std::move(values));
  return code;
}

RlsValue RegionalLevelSet::sample(const Srg& grid, const LevelValues& values, const Vec3& x) {
  const Srg::Stencil s = grid.locate(x);
  std::array<WeightedRls, 8> terms;
  for (int c = 0; c < 8; ++c) terms[c] = {values[s.level][s.nodes[c]], s.weights[c]};
  return weighted_sum(terms);
}

RlsValue RegionalLevelSet::sample(const Vec3& x) const { return sample(grid_, values_, x); }

std::vector<std::uint8_t> RegionalLevelSet::band_levels(const Srg& grid, const LevelValues& values,
                                                        double band_h, double travel) {
  return dilate(grid, band_seed(grid, values, band_h, travel), 0);
}

std::vector<std::uint8_t> RegionalLevelSet::band_seed(const Srg& grid, const LevelValues& values, double band_h,
                                                      double travel) {
  const double reach = band_h * grid.h() + travel;
  std::vector<std::uint8_t> seed(grid.cell_count(), 0);
  tbb::parallel_for(0, grid.cell_count(), [&](int c) { seed[c] = may_reach_interface(grid, values, c, reach); });
  return seed;
}

std::vector<std::uint8_t> RegionalLevelSet::dilate(const Srg& grid, const std::vector<std::uint8_t>& seed, int margin) {
  // Level 2 within `margin` cells of a seed, level 1 one cell further.
  const Ijk n = grid.cells();
  std::vector<std::uint8_t> level(grid.cell_count(), 0);
  const int r2 = margin, r1 = margin + 1;
  for (int c = 0; c < grid.cell_count(); ++c) {
    if (!seed[c]) continue;
    const Ijk cc = grid.cell_coord(c);
    for (int dz = -r1; dz <= r1; ++dz) {
      for (int dy = -r1; dy <= r1; ++dy) {
        for (int dx = -r1; dx <= r1; ++dx) {
          const Ijk q = {cc[0] + dx, cc[1] + dy, cc[2] + dz};
          if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= n[0] || q[1] >= n[1] || q[2] >= n[2]) continue;
          const int r = std::max({std::abs(dx), std::abs(dy), std::abs(dz)});
          auto& lv = level[grid.cell_index(q)];
          lv = std::max<std::uint8_t>(lv, r <= r2 ? 2 : 1);
        }
      }
    }
  }
  return level;
}

void RegionalLevelSet::restrict_to_coarse(const Srg& grid, LevelValues& values) {
  for (int fine = Srg::kFinest; fine > 0; --fine) {
    for (int i = 0; i < grid.node_count(fine); ++i) {
      for (int coarse = fine - 1; coarse >= 0; --coarse) {
        const int j = grid.coarser_twin(fine, i, coarse);
        if (j >= 0) values[coarse][j] = values[fine][i];
      }
    }
  }
}

void RegionalLevelSet::update_adjacent_materials(const std::function<MaterialId(int, int)>& ether_material) {
  std::vector<std::vector<MaterialId>> adj(regions_.size());
  // Neighbours at eps = one grid step of the node's level, along the six axis directions.
  for (int l = 0; l < Srg::kLevels; ++l) {
    for (int i = 0; i < grid_.node_count(l); ++i) {
      const int k = values_[l][i].code;
      if (k <= 0) continue;
      const Ijk p = grid_.node_coord(l, i);
      for (int a = 0; a < 3; ++a) {
        for (int s : {-1, 1}) {
          Ijk q = p;
          q[a] += s;
          const int j = grid_.find_node(l, q);
          if (j >= 0 && values_[l][j].code == 0) adj[k].push_back(ether_material(l, j));
        }
      }
    }
  }
  for (size_t k = 0; k < regions_.size(); ++k) {
    std::sort(adj[k].begin(), adj[k].end());
    adj[k].erase(std::unique(adj[k].begin(), adj[k].end()), adj[k].end());
    regions_[k].adjacent = std::move(adj[k]);
  }
}

size_t RegionalLevelSet::memory_bytes() const {
  size_t b = grid_.memory_bytes();
  for (const auto& v : values_) b += v.capacity() * sizeof(RlsValue);
  return b;
}

}  // namespace meniscus::tracker
