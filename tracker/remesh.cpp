// Type-1 and type-2 remeshing: node materials -> per-material marching cubes loops with Eq. 16
// stencil points -> clipped S + new triangles, stitched; the region grows until the stitch
// closes. Type-2 runs the same on the h cells inside 2h cells, growing by whole 2h cells.
#include "tracker/remesh.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <iterator>
#include <optional>
#include <set>
#include <unordered_map>

#include "tracker/cell_test.hpp"
#include "tracker/clip_mesh.hpp"
#include "tracker/marching_cubes.hpp"
#include "tracker/mesh_connectivity.hpp"
#include "tracker/stitch.hpp"
#include "tracker/triangle_bins.hpp"

namespace meniscus::tracker {
namespace {

constexpr int kMeshLevel = Srg::kMeshLevel;

// The 2h cells that hold some cells of `level` (floor halving: `>>` on negative coordinates).
std::vector<Ijk> mesh_cells_of(const std::vector<Ijk>& cells, int level) {
  std::vector<Ijk> out;
  out.reserve(cells.size());
  const int shift = level - kMeshLevel;
  for (const Ijk& c : cells) out.push_back({c[0] >> shift, c[1] >> shift, c[2] >> shift});
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

MaterialId liquid_or_air(int code) { return code >= kFirstLiquid ? code : kAir; }

struct Attempt {
  SurfaceMesh mesh;
  StitchResult stitch;
  int removed = 0;
  int added = 0;
  std::set<Ijk> grow;
  std::vector<int> near;  // triangles of the clipped S near the cut
};

// The first defect of S around the vertices flagged (those of the triangles that changed), or "".
// Every edge at a flagged vertex has all its triangles among those that touch a flagged vertex,
// so the check there is exact, at the cost of the neighbourhood, not of S.
std::string local_defect(const SurfaceMesh& s, const std::vector<char>& flag) {
  std::unordered_map<int, int> local_id;  // vertex of S -> compact id
  std::vector<Vec3> pos;
  std::vector<std::array<int, 3>> tris;
  std::vector<int> flagged;
  auto local = [&](int v) {
    auto [it, inserted] = local_id.try_emplace(v, static_cast<int>(pos.size()));
    if (inserted) {
      pos.push_back(s.positions()[v]);
      if (flag[v]) flagged.push_back(it->second);
    }
    return it->second;
  };
  for (const Triangle& t : s.triangles()) {
    if (flag[t.v[0]] || flag[t.v[1]] || flag[t.v[2]]) tris.push_back({local(t.v[0]), local(t.v[1]), local(t.v[2])});
  }
  const MeshConnectivity conn(static_cast<int>(pos.size()), tris);
  return validate_around(conn, pos, flagged).first();
}

// How far around the marked cells (in cells, by triangle centroid) a patch reaches: the cut
// triangles lie within one cell, their neighbours within two, and the neighbours' neighbours
// (whose fans the local check reads) within three, while edges stay shorter than a cell.
constexpr int kPatchReach = 3;

// The part of S an attempt works on, as a mesh of its own with compact vertex ids.
struct Patch {
  std::vector<int> slots;   // triangles of S, ascending
  std::vector<int> global;  // patch vertex -> vertex of S
  SurfaceMesh mesh;
  /// The patch vertices on the patch's own open boundary, found when first asked for: only
  /// hole filling and the erased-vertex record need them, and the search costs a pass over
  /// every edge of the patch, every growth round.
  const std::vector<char>& rim() const {
    if (rim_.empty()) {
      rim_.assign(mesh.vertex_count() + 1, 0);  // one more, so that the empty check means unset
      std::vector<int> all(mesh.triangle_count());
      for (int t = 0; t < mesh.triangle_count(); ++t) all[t] = t;
      for (const BoundaryHalfEdge& h : boundary_half_edges(mesh.triangles(), all, all)) rim_[h.from] = rim_[h.to] = 1;
    }
    return rim_;
  }

 private:
  mutable std::vector<char> rim_;
};

// `cells` on the bins' own (2h) lattice.
Patch extract_patch(const SurfaceMesh& s, const TriangleBins& bins, const MarkedCells& cells) {
  Patch p;
  p.slots = bins.near(cells, kPatchReach);
  std::unordered_map<int, int> local;
  for (int t : p.slots) {
    const Triangle& tri = s.triangles()[t];
    std::array<int, 3> v;
    for (int k = 0; k < 3; ++k) {
      auto [it, inserted] = local.try_emplace(tri.v[k], static_cast<int>(p.global.size()));
      if (inserted) {
        p.global.push_back(tri.v[k]);
        p.mesh.add_vertex(s.positions()[tri.v[k]], s.vertex_materials()[tri.v[k]]);
      }
      v[k] = it->second;
    }
    p.mesh.add_triangle(v[0], v[1], v[2], tri.material);
  }
  return p;
}

// Puts the remeshed patch into S: the patch's vertices take its positions (the cut snaps some
// onto lattice planes), its new vertices that a triangle uses are appended, its triangles
// replace the patch's.
void splice(SurfaceMesh& s, TriangleBins& bins, const Patch& p, const SurfaceMesh& result) {
  std::vector<char> used(result.vertex_count(), 0);
  for (const Triangle& t : result.triangles()) used[t.v[0]] = used[t.v[1]] = used[t.v[2]] = 1;
  std::vector<int> global(result.vertex_count(), -1);
  for (int v = 0; v < result.vertex_count(); ++v) {
    if (v < static_cast<int>(p.global.size())) {
      global[v] = p.global[v];
      s.mutable_positions()[global[v]] = result.positions()[v];
    } else if (used[v]) {
      global[v] = s.add_vertex(result.positions()[v], result.vertex_materials()[v]);
    }
  }
  std::vector<Triangle> added;
  added.reserve(result.triangle_count());
  for (const Triangle& t : result.triangles()) {
    added.push_back({{global[t.v[0]], global[t.v[1]], global[t.v[2]]}, t.material});
  }
  const auto moves = s.replace_triangles(p.slots, added);
  bins.replaced(s, p.slots, static_cast<int>(added.size()), moves);
}

class Remesher {
 public:
  Remesher(const Srg& grid, const Voxelization& vox, const MaterialField& field, const RemeshOptions& opt)
      : grid_(grid), vox_(vox), field_(field), opt_(opt), level_(opt.level) {}

  bool remeshable(const Ijk& c) const {
    for (int k = 0; k < 8; ++k) {
      if (grid_.find_node(level_, cell_corner(c, k)) < 0) return false;
    }
    return true;
  }

  /// One try on the patch (its own open boundary, its rim, is left open).
  Attempt run(const Patch& patch, const MarkedCells& cells, bool fill_holes) const {
    const SurfaceMesh& s = patch.mesh;
    Attempt at;
    ClipResult clip = clip_out_cells(s, cells);
    at.removed = clip.triangles_removed;
    at.mesh = std::move(clip.mesh);
    const OpenBoundary boundary(at.mesh, clip.near, clip.cut, cells);
    const int before = at.mesh.triangle_count();
    at.near = std::move(clip.near);
    const CubeTopology& topo = cube_topology();
    std::unordered_map<std::uint64_t, int> interior;  // edge id * 64 + material -> vertex
    std::vector<PatchPolygon> polygons;
    std::vector<std::array<std::int8_t, 3>> fan;
    std::array<CubeLoop, 6> loops;
    for (const Ijk& c : cells.sorted()) {
      std::array<int, 8> nodes, codes;
      for (int k = 0; k < 8; ++k) {
        nodes[k] = grid_.find_node(level_, cell_corner(c, k));
        codes[k] = liquid_or_air(field_[level_][nodes[k]].code);
      }
      std::array<int, 8> liquids = codes;
      std::sort(liquids.begin(), liquids.end());
      for (int i = 0; i < 8; ++i) {
        const MaterialId x = liquids[i];
        if (x < kFirstLiquid || (i > 0 && liquids[i - 1] == x)) continue;
        const int n = contour_cube(codes, x, loops);
        for (int l = 0; l < n; ++l) {
          const CubeLoop& loop = loops[l];
          std::array<std::int64_t, 12> key{};
          std::array<int, 12> vertex{};
          for (int i_e = 0; i_e < loop.size; ++i_e) {
            const int e = loop.edges[i_e];
            const int ca = topo.edge_corners[e][0], cb = topo.edge_corners[e][1];
            const int axis = (ca ^ cb) == 1 ? 0 : ((ca ^ cb) == 2 ? 1 : 2);
            const Ijk lower = cell_corner(c, ca);
            const std::uint64_t id = MarkedCells::edge_id(lower, axis);
            key[e] = static_cast<std::int64_t>(id);
            vertex[e] = stencil(at, boundary, cells, interior, id, lower, axis, nodes[ca], nodes[cb], x);
          }
          PatchPolygon pg;
          pg.material = x;
          bool on_boundary = false;
          for (int i_e = 0; i_e < loop.size; ++i_e) {
            const int e0 = loop.edges[i_e], e1 = loop.edges[(i_e + 1) % loop.size];
            int face = -1;
            for (int f = 0; f < 6 && face < 0; ++f) {
              const auto& fe = topo.face_edges[f];
              if (std::count(fe.begin(), fe.end(), e0) && std::count(fe.begin(), fe.end(), e1)) face = f;
            }
            Ijk nb = c;
            nb[face / 2] += face % 2 ? 1 : -1;
            const bool boundary_face = !cells.contains(nb);
            on_boundary |= boundary_face;
            pg.vertices.push_back(vertex[e0]);
            pg.faces.push_back(static_cast<std::int8_t>(boundary_face ? face : -1));
            pg.cells.push_back(c);
          }
          if (on_boundary) {
            polygons.push_back(std::move(pg));
            continue;
          }
          // Inside the region: the fan follows the lattice edge ids, so the passes of two
          // materials over one interface make the same triangles, reversed.
          fan.clear();
          triangulate_loop(loop, key, fan);
          int centre = -1;
          if (loop.size > 4) {
            Vec3 sum = Vec3::Zero();
            for (int e : edges_by_key(loop, key)) sum += at.mesh.positions()[vertex[e]];
            centre = at.mesh.add_vertex(sum / loop.size, x);
          }
          auto corner = [&](int e) { return e == kLoopCentre ? centre : vertex[e]; };
          for (const auto& t : fan) at.mesh.add_triangle(corner(t[0]), corner(t[1]), corner(t[2]), x);
        }
      }
    }
    at.stitch = stitch(at.mesh, boundary, polygons, cells, false);
    if (fill_holes && at.stitch.unmatched > 0) at.stitch.holes_filled = fill_mesh_holes(at.mesh, &patch.rim());
    at.grow.insert(at.stitch.grow.begin(), at.stitch.grow.end());
    at.added = at.mesh.triangle_count() - before;
    return at;
  }

 private:
  // The stencil point of material x on a lattice edge (Alg. 2).
  int stencil(Attempt& at, const OpenBoundary& boundary, const MarkedCells& cells,
              std::unordered_map<std::uint64_t, int>& interior, std::uint64_t id, const Ijk& lower, int axis,
              int na, int nb, MaterialId x) const {
    // The edge lies on the region boundary when one of its four cells is not marked.
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    std::vector<Ijk> unmarked;
    for (int d = 0; d < 4; ++d) {
      Ijk c = lower;
      c[u] -= d & 1;
      c[w] -= d >> 1;
      if (!cells.contains(c)) unmarked.push_back(c);
    }
    if (!unmarked.empty()) {
      // S is kept beyond the boundary face: its crossing is the stencil point (stitched later).
      const int v = boundary.vertex_on_edge(id, x);
      if (v >= 0) return v;
      at.grow.insert(unmarked.begin(), unmarked.end());
    }
    auto [it, inserted] = interior.try_emplace(id * 64 + x, -1);
    if (!inserted) return it->second;
    const RlsValue& fa = field_[level_][na];
    const RlsValue& fb = field_[level_][nb];
    const MaterialId other = liquid_or_air(fa.code) == x ? liquid_or_air(fb.code) : liquid_or_air(fa.code);
    double t = -1.0;
    if (other == kAir && !classify_edge(vox_, na, nb, axis, level_).ridging) {
      // x against air with one crossing of x: the crossing itself (Alg. 3: where an RLS
      // isosurface crosses instead, x is the region's material, which S does not cross here).
      const auto& st = vox_.start[level_][axis];
      int count = 0;
      for (int k = st[na]; k < st[na + 1]; ++k) {
        const EdgeCrossing& e = vox_.crossings[level_][axis][k];
        if (e.material == x) {
          ++count;
          t = e.t;
        }
      }
      if (count != 1) t = -1.0;
    }
    if (t < 0) {
      // Eq. 16: the interface between the two nodes' materials, from their distances to their
      // own surfaces; the same point for either material's pass.
      double da = fa.d, db = fb.d;
      if (opt_.region_distance && is_region_surface(fa.code) != is_region_surface(fb.code)) {
        da = (*opt_.region_distance)[level_][na].d, db = (*opt_.region_distance)[level_][nb].d;
      }
      const double sum = da + db;
      t = sum > 0 ? da / sum : 0.5;
    }
    t = std::clamp(t, opt_.min_fraction, 1.0 - opt_.min_fraction);
    const Vec3 pa = grid_.node_position(level_, na), pb = grid_.node_position(level_, nb);
    it->second = at.mesh.add_vertex(pa + t * (pb - pa), x);
    return it->second;
  }

  const Srg& grid_;
  const Voxelization& vox_;
  const MaterialField& field_;
  const RemeshOptions& opt_;
  const int level_;
};

}  // namespace

std::vector<Ijk> level_cells_of(const std::vector<Ijk>& mesh_cells, int level) {
  const int shift = level - kMeshLevel, n = 1 << shift;
  std::vector<Ijk> out;
  out.reserve(size_t(n * n * n) * mesh_cells.size());
  for (const Ijk& c : mesh_cells) {
    for (int k = 0; k < n * n * n; ++k) out.push_back({(c[0] << shift) + k % n, (c[1] << shift) + k / n % n, (c[2] << shift) + k / (n * n)});
  }
  return out;
}

RemeshStats& RemeshStats::operator+=(const RemeshStats& o) {
  cells += o.cells;
  growth_rounds += o.growth_rounds;
  holes_filled += o.holes_filled;
  triangles_removed += o.triangles_removed;
  triangles_added += o.triangles_added;
  skipped += o.skipped;
  refused += o.refused;
  if (o.reverted) {
    reverted = true;
    failure = o.failure;
  }
  std::vector<Ijk> both;
  std::set_union(region.begin(), region.end(), o.region.begin(), o.region.end(), std::back_inserter(both));
  region = std::move(both);
  for (const auto& [m, dv] : o.volume_change) volume_change[m] += dv;
  erased.insert(erased.end(), o.erased.begin(), o.erased.end());
  return *this;
}

namespace {

// Whether splicing `after` in place of `before` takes more of some material's volume than
// options allow (a gain is a repair: an inside-out fold counts negative until it is undone). The two patches share their rim, so the difference of their (open) volume
// sums is the exact change, whatever the origin.
std::map<MaterialId, double> volume_change(const SurfaceMesh& before, const SurfaceMesh& after) {
  std::map<MaterialId, double> change;
  for (const auto* m : {&before, &after}) {
    const double sign = m == &after ? 1.0 : -1.0;
    const auto& p = m->positions();
    for (const Triangle& t : m->triangles()) change[t.material] += sign * p[t.v[0]].dot(p[t.v[1]].cross(p[t.v[2]])) / 6.0;
  }
  return change;
}

bool changes_too_much_volume(const SurfaceMesh& before, const SurfaceMesh& after, double cell,
                             const RemeshOptions& options) {
  if (!options.volumes || options.max_volume_change <= 0) return false;
  for (const auto& [material, dv] : volume_change(before, after)) {
    const auto it = options.volumes->find(material);
    const double v = it == options.volumes->end() ? 0.0 : it->second;
    if (-dv > 8 * cell * cell * cell && -dv > options.max_volume_change * v) return true;
  }
  return false;
}

}  // namespace

RemeshStats remesh_cells(SurfaceMesh& mesh, const Srg& grid, const Voxelization& vox, const MaterialField& field,
                         const std::vector<Ijk>& marked, const RemeshOptions& options, TriangleBins* bins) {
  RemeshStats stats;
  if (marked.empty()) return stats;
  const Remesher remesher(grid, vox, field, options);
  const int level = options.level;
  MarkedCells cells(grid.origin(), grid.spacing(level));
  for (const Ijk& c : marked) {
    if (remesher.remeshable(c)) cells.insert(c);
  }
  // The 2h cells around the region, for the bins (on the 2h lattice) and the flood fill.
  const auto on_mesh_lattice = [&] {
    MarkedCells out(grid.origin(), grid.spacing(kMeshLevel));
    for (const Ijk& c : mesh_cells_of(cells.sorted(), level)) out.insert(c);
    return out;
  };
  std::optional<TriangleBins> own;
  if (!bins) bins = &own.emplace(mesh, on_mesh_lattice());
  Attempt at;
  Patch patch;
  for (int round = 0;; ++round) {
    const bool last = round >= options.max_growth;
    patch = extract_patch(mesh, *bins, level == kMeshLevel ? cells : on_mesh_lattice());
    at = remesher.run(patch, cells, last && options.fill_holes);
    if ((at.stitch.unmatched == 0 && at.grow.empty()) || last) break;
    // Grow, then flood again: the new cells' other faces must be simple too.
    std::vector<Ijk> wanted = cells.sorted();
    for (const Ijk& c : at.grow) {
      if (!cells.contains(c) && remesher.remeshable(c)) wanted.push_back(c);
    }
    int grown = 0;
    for (const Ijk& c : level_cells_of(grow_to_simple_faces(grid, vox, mesh_cells_of(wanted, level)), level)) {
      if (!cells.contains(c) && remesher.remeshable(c)) {
        cells.insert(c);
        ++grown;
      }
    }
    if (options.max_cells > 0 && static_cast<int>(mesh_cells_of(cells.sorted(), level).size()) > options.max_cells) {
      stats.skipped = 1;
      return stats;
    }
    if (grown == 0) {
      // Nothing left to grow into: go straight to the last resort.
      if (!options.fill_holes) break;
      at = remesher.run(patch, cells, true);
      break;
    }
    ++stats.growth_rounds;
  }
  stats.region = mesh_cells_of(cells.sorted(), level);  // sorted as std::binary_search reads it
  stats.cells = static_cast<int>(stats.region.size());
  stats.holes_filled = at.stitch.holes_filled;
  stats.triangles_removed = at.removed;
  stats.triangles_added = at.added;
  std::vector<char> flag(at.mesh.vertex_count(), 0);
  for (int t : at.near) {
    for (int v : at.mesh.triangles()[t].v) flag[v] = 1;
  }
  for (int t = at.mesh.triangle_count() - at.added; t < at.mesh.triangle_count(); ++t) {
    for (int v : at.mesh.triangles()[t].v) flag[v] = 1;
  }
  if (const std::string defect = local_defect(at.mesh, flag); !defect.empty()) {
    stats.reverted = true;
    stats.failure = "remeshing left " + defect;
    stats.region.clear();  // S is left as it was there
    return stats;
  }
  if (changes_too_much_volume(patch.mesh, at.mesh, grid.spacing(kMeshLevel), options)) {
    stats.refused = 1;
    stats.region.clear();
    return stats;
  }
  if (options.record_erased) {
    // The patch's vertices come first in the result; those it no longer uses were erased (its
    // rim is shared with the rest of S).
    stats.volume_change = volume_change(patch.mesh, at.mesh);
    std::vector<char> used(at.mesh.vertex_count(), 0);
    for (const Triangle& t : at.mesh.triangles()) used[t.v[0]] = used[t.v[1]] = used[t.v[2]] = 1;
    const std::vector<char>& rim = patch.rim();
    for (int v = 0; v < patch.mesh.vertex_count(); ++v) {
      if (!used[v] && !rim[v]) stats.erased.emplace_back(patch.mesh.vertex_materials()[v], patch.mesh.positions()[v]);
    }
  }
  splice(mesh, *bins, patch, at.mesh);  // unused vertices stay until the caller drops them
  return stats;
}

}  // namespace meniscus::tracker
