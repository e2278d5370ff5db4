// Which RLS regions meet S, the cells that contour them into S, and their removal afterwards.
#include "tracker/region_coupling.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <set>

#include "tracker/redistance_rls.hpp"

namespace meniscus::tracker {
namespace {

constexpr int kMeshLevel = Srg::kMeshLevel;

bool invalid(const NodeState& s) {
  return s.kind == NodeState::Kind::self_intersecting || s.kind == NodeState::Kind::intra_intersecting;
}

MaterialId s_material(const NodeState& s) { return s.kind == NodeState::Kind::inside ? s.material : kAir; }

// Whether S passes through the 2h cell: a crossing on one of its twelve edges, a corner in an
// invalid state, or corners in different materials of S.
bool crossed_by_s(const Voxelization& vox, const std::array<int, 8>& n) {
  const auto& states = vox.states[kMeshLevel];
  for (int k = 0; k < 8; ++k) {
    if (invalid(states[n[k]]) || s_material(states[n[k]]) != s_material(states[n[0]])) return true;
  }
  for (int a = 0; a < 3; ++a) {
    const auto& start = vox.start[kMeshLevel][a];
    for (int k = 0; k < 8; ++k) {
      if (k >> a & 1) continue;  // the edge along a starts at the corner without bit a
      if (start[n[k] + 1] > start[n[k]]) return true;
    }
  }
  return false;
}

// The region codes at a 2h cell's nodes: its 27 h nodes where it is refined to h (and `on_h`),
// else its eight corners.
template <class F>
void for_codes(const Srg& grid, const RegionNodes& nodes, const Ijk& c, bool on_h, F&& f) {
  if (on_h && grid.has_fine_nodes(c)) {
    for (int k = 0; k < 27; ++k) {
      const int n = grid.find_node(Srg::kFinest, fine_node_of_cell(c, k));
      if (n >= 0) f(nodes.value[Srg::kFinest][n].code);
    }
    return;
  }
  for (int k = 0; k < 8; ++k) f(nodes.value[kMeshLevel][grid.find_node(kMeshLevel, cell_corner(c, k))].code);
}

}  // namespace

Aabb region_bounds(const RegionalLevelSet& rls) {
  Aabb b;
  const Srg& g = rls.grid();
  for (int l = 0; l < Srg::kLevels; ++l) {
    const auto& v = rls.values()[l];
    for (int i = 0; i < g.node_count(l); ++i) {
      if (v[i].code > 0) b.extend(g.node_position(l, i));
    }
  }
  return b;
}

std::vector<std::uint8_t> region_band_levels(const RegionalLevelSet& rls, const Srg& grid,
                                             std::vector<std::uint8_t> levels) {
  if (levels.empty()) levels.assign(grid.cell_count(), 0);
  const std::vector<std::uint8_t> around_s = levels;
  const Srg& g = rls.grid();
  const Vec3 reach = Vec3::Constant(grid.spacing(0));
  // Calls f(node's value, background cell) for the cells within `reach` of every region node.
  const auto for_cells = [&](auto&& f) {
    for (int l = 0; l < Srg::kLevels; ++l) {
      const auto& v = rls.values()[l];
      for (int i = 0; i < g.node_count(l); ++i) {
        if (v[i].code <= 0) continue;
        const Vec3 x = g.node_position(l, i);
        const Ijk lo = grid.cell_of(x - reach), hi = grid.cell_of(x + reach);
        for (int z = lo[2]; z <= hi[2]; ++z) {
          for (int y = lo[1]; y <= hi[1]; ++y) {
            for (int c = lo[0]; c <= hi[0]; ++c) f(v[i], grid.cell_index({c, y, z}));
          }
        }
      }
    }
  };
  // The regions that reach into S's band may meet S: type-2 remeshing contours them on the h
  // cells (§6.1), so they have the RLS level near their isosurface; the mesh level elsewhere.
  std::set<int> near_s;
  for_cells([&](const RlsValue& v, int cell) {
    if (around_s[cell] >= kMeshLevel) near_s.insert(v.code);
  });
  for_cells([&](const RlsValue& v, int cell) {
    const bool fine = v.d < grid.spacing(0) && near_s.count(v.code);
    levels[cell] = std::max<std::uint8_t>(levels[cell], fine ? Srg::kFinest : kMeshLevel);
  });
  return levels;
}

RegionNodes sample_regions(const RegionalLevelSet& rls, const Srg& grid) {
  RegionNodes out;
  Aabb near = region_bounds(rls);
  const double far = std::numeric_limits<float>::max();
  for (int l = 0; l < Srg::kLevels; ++l) out.value[l].assign(grid.node_count(l), RlsValue(0, far));
  if (near.empty()) return out;
  near.min -= Vec3::Constant(2 * grid.spacing(0));
  near.max += Vec3::Constant(2 * grid.spacing(0));
  for (int l = 0; l < Srg::kLevels; ++l) {
    for (int i = 0; i < grid.node_count(l); ++i) {
      const Vec3 x = grid.node_position(l, i);
      if (near.contains(x)) out.value[l][i] = rls.sample(x);
    }
  }
  return out;
}

Coupling couple_regions(const Srg& grid, const Voxelization& vox, const RegionNodes& nodes, bool on_h) {
  const auto& r = nodes.value[kMeshLevel];
  const auto& fine = nodes.value[Srg::kFinest];
  // Cells with a region node at a corner or, at the h level, inside or on them.
  std::set<Ijk> candidates;
  for (int i = 0; i < grid.node_count(kMeshLevel); ++i) {
    if (r[i].code <= 0) continue;
    const Ijk p = grid.node_coord(kMeshLevel, i);
    for (int k = 0; k < 8; ++k) candidates.insert({p[0] - (k & 1), p[1] - (k >> 1 & 1), p[2] - (k >> 2 & 1)});
  }
  for (int i = 0; on_h && i < grid.node_count(Srg::kFinest); ++i) {
    if (fine[i].code <= 0) continue;
    const Ijk p = grid.node_coord(Srg::kFinest, i);
    for (int k = 0; k < 8; ++k) candidates.insert({(p[0] - (k & 1)) >> 1, (p[1] - (k >> 1 & 1)) >> 1, (p[2] - (k >> 2 & 1)) >> 1});
  }
  struct Cell {
    Ijk c;
    std::array<int, 8> n;
    bool crossed;
  };
  std::vector<Cell> cells;
  std::set<int> coupled;
  for (const Ijk& c : candidates) {
    Cell cell{c, {}, false};
    bool complete = true;
    for (int k = 0; k < 8 && complete; ++k) complete = (cell.n[k] = grid.find_node(kMeshLevel, cell_corner(c, k))) >= 0;
    if (!complete) continue;
    cell.crossed = crossed_by_s(vox, cell.n);
    if (cell.crossed) {
      for_codes(grid, nodes, c, on_h, [&](int code) {
        if (code > 0) coupled.insert(code);
      });
    }
    cells.push_back(cell);
  }
  Coupling out;
  out.regions.assign(coupled.begin(), coupled.end());
  for (const Cell& cell : cells) {
    int inside = 0, all = 0;
    for_codes(grid, nodes, cell.c, on_h, [&](int code) {
      inside += coupled.count(code) > 0;
      ++all;
    });
    // The isosurface of a coupled region crosses the cell, or the cell lies inside one and S
    // crosses it (the extreme case of §5.3).
    if ((inside > 0 && inside < all) || (inside == all && cell.crossed)) out.cells.push_back(cell.c);
  }
  return out;
}

std::vector<int> staying_regions(const RegionalLevelSet& rls, const Coupling& coupling, const RegionNodes& nodes,
                                 const MaterialField& field, const std::vector<std::vector<Ijk>>& type2,
                                 const std::vector<Ijk>& type1, const Srg& grid) {
  std::map<int, int> holder;  // region code -> the type-2 region holding it, -1 when several
  std::set<int> joining;      // codes that meet their own liquid or lie in type-1 cells
  for (size_t t = 0; t < type2.size(); ++t) {
    std::set<int> codes, liquids;
    for (const Ijk& c : type2[t]) {
      for (int k = 0; k < 27; ++k) {
        const int n = grid.find_node(Srg::kFinest, fine_node_of_cell(c, k));
        if (n < 0) continue;
        if (nodes.value[Srg::kFinest][n].code > 0) codes.insert(nodes.value[Srg::kFinest][n].code);
        if (field[Srg::kFinest][n].code >= kFirstLiquid) liquids.insert(field[Srg::kFinest][n].code);
      }
    }
    for (int code : codes) {
      const auto [it, fresh] = holder.try_emplace(code, static_cast<int>(t));
      if (!fresh) it->second = -1;
      if (liquids.count(rls.region(code).material)) joining.insert(code);
    }
  }
  for (const Ijk& c : type1) {
    for (int k = 0; k < 8; ++k) {
      const int n = grid.find_node(kMeshLevel, cell_corner(c, k));
      if (n >= 0 && nodes.value[kMeshLevel][n].code > 0) joining.insert(nodes.value[kMeshLevel][n].code);
    }
  }
  // A fragment of fewer than 16 h nodes, about (2.5h)^3 (§7's particle size; rearrangement
  // tears them off a spreading region), joins S, where the quality pass makes debris of it.
  std::map<int, int> inside;  // h nodes per region code
  for (const RlsValue& v : nodes.value[Srg::kFinest]) {
    if (v.code > 0) ++inside[v.code];
  }
  std::vector<int> out;
  for (int code : coupling.regions) {
    const RegionInfo& info = rls.region(code);
    const auto it = holder.find(code);
    if (info.material < kFirstLiquid || info.wrapping >= kFirstLiquid || it == holder.end() || it->second < 0 ||
        joining.count(code) || inside[code] < 16 || static_cast<int>(out.size()) == kMaxRegionSurfaces) {
      continue;
    }
    out.push_back(code);
  }
  return out;
}

void apply_region_materials(MaterialField& field, const RegionalLevelSet& rls, const RegionNodes& nodes,
                            const Coupling& coupling, const Srg& grid, const std::vector<int>& staying) {
  const auto& regions = coupling.regions;
  auto coupled = [&](int code) { return std::binary_search(regions.begin(), regions.end(), code); };
  for (int l = 0; l < Srg::kLevels; ++l) {
    for (size_t i = 0; i < field[l].size(); ++i) {
      const RlsValue& r = nodes.value[l][i];
      // Wrapping mode (§6.2): a wrapped region's nodes are inside its wrapping liquid, so the
      // remeshing builds that liquid's film around the region instead of opening it.
      if (!coupled(r.code)) continue;
      const RegionInfo& info = rls.region(r.code);
      const auto stays = std::lower_bound(staying.begin(), staying.end(), r.code);
      const MaterialId m = stays != staying.end() && *stays == r.code
                               ? kRegionSurface + static_cast<int>(stays - staying.begin())
                               : info.wrapping >= kFirstLiquid ? info.wrapping : info.material;
      field[l][i] = {m, r.d};
    }
  }
  // A film that ruptures (its region was wrapped and is no longer, §6.2) goes with the region:
  // an ether node of the film's liquid lying between the region's interface and S's within two
  // mesh cells is part of the film, and turns to air with it.
  bool rupturing = false;
  for (int code : regions) rupturing = rupturing || (rls.region(code).film >= kFirstLiquid && rls.region(code).wrapping < kFirstLiquid);
  const double film = 2 * grid.spacing(kMeshLevel);
  // Each node once (neighbouring cells share nodes, and a film node turns to air).
  std::array<std::vector<char>, Srg::kLevels> seen;
  for (int l = kMeshLevel; l < Srg::kLevels; ++l) seen[l].assign(field[l].size(), 0);
  const auto ether = [&](int level, int n) {
    if (n < 0 || seen[level][n]) return;
    seen[level][n] = 1;
    const RlsValue& r = nodes.value[level][n];
    RlsValue& f = field[level][n];
    if (rupturing && r.code == 0 && f.code >= kFirstLiquid && r.d + f.d < film) {
      f = {kAir, f.d};
    } else if (!coupled(r.code) && r.d < f.d) {
      f.d = r.d;
    }
  };
  for (const Ijk& c : coupling.cells) {
    for (int k = 0; k < 8; ++k) ether(kMeshLevel, grid.find_node(kMeshLevel, cell_corner(c, k)));
    // The h nodes of the cell, for type-2 remeshing on the h cells.
    for (int k = 0; k < 27; ++k) ether(Srg::kFinest, grid.find_node(Srg::kFinest, fine_node_of_cell(c, k)));
  }
}

void remove_regions(RegionalLevelSet& rls, const std::vector<int>& regions) {
  if (regions.empty()) return;
  for (int code : regions) rls.region(code).attached = false;
  RegionalLevelSet::LevelValues values = rls.values();
  for (auto& level : values) {
    for (RlsValue& v : level) {
      if (std::binary_search(regions.begin(), regions.end(), v.code)) v.code = 0;
    }
  }
  Srg grid = rls.grid();
  rls.assign(std::move(grid), std::move(values));
  redistance_rls(rls);
}

}  // namespace meniscus::tracker
