// Edge-wise cell test on the mesh level (2h) and the flood fill to simple region boundaries.
#include "tracker/cell_test.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <set>

#include "tracker/marked_cells.hpp"
#include "tracker/mesh_connectivity.hpp"

namespace meniscus::tracker {
namespace {

constexpr int kMeshLevel = Srg::kMeshLevel;
// Two copies of a contact interface that cross by less than this fraction of the edge (0.1 h)
// are a contact, not a ridge (§5.3: sums close to 2h are not marked).
constexpr float kContactTolerance = 0.05f;

bool invalid(const NodeState& s) {
  return s.kind == NodeState::Kind::self_intersecting || s.kind == NodeState::Kind::intra_intersecting;
}

MaterialId material_of(const NodeState& s) { return s.kind == NodeState::Kind::empty ? kAir : s.material; }

// Whether walking the edge takes some material's inside count outside {0, 1} (a leave before
// an enter is an inside-out fold, two enters an overlap of one material), or stays inside two
// materials at once for longer than a contact. Both can lie between two nodes (bodies crushed
// or pressed thinner than 2h), where no node state shows them. The walk starts from the node's
// state as this axis's scan saw it, so a node on a surface (a face on a lattice plane, a grid
// line inside an interface) is on the same side as for the edge's crossings; crossings at one
// point (a line grazing a surface, a contact crossed where it meets another) count as one.
template <class It>
bool inconsistent_order(const NodeState& from, It begin, It end) {
  if (invalid(from)) return true;
  std::array<std::pair<MaterialId, int>, 8> count{};
  int n = 0, inside = 0;
  float overlap_from = 0;
  if (from.kind == NodeState::Kind::inside) {
    count[n++] = {from.material, 1};
    inside = 1;
  }
  constexpr float kSamePoint = 1e-5f;
  for (It c = begin; c != end;) {
    It group_end = c;
    for (; group_end != end && group_end->t - c->t <= kSamePoint; ++group_end) {
      int k = 0;
      while (k < n && count[k].first != group_end->material) ++k;
      if (k == n) {
        if (n == static_cast<int>(count.size())) return true;  // eight materials on one edge
        count[n++] = {group_end->material, 0};
      }
      count[k].second += group_end->sign;
    }
    const int before = inside;
    inside = 0;
    for (int q = 0; q < n; ++q) {
      if (count[q].second < 0 || count[q].second > 1) return true;
      inside += count[q].second;
    }
    if (before < 2 && inside >= 2) overlap_from = c->t;
    if (before >= 2 && inside < 2 && c->t - overlap_from > kContactTolerance) return true;
    c = group_end;
  }
  return false;
}

}  // namespace

EdgeClass classify_edge(const Voxelization& vox, int node, int next, int axis, int level) {
  EdgeClass e;
  const auto& states = vox.states[level];
  const auto& start = vox.start[level][axis];
  const auto& cross = vox.crossings[level][axis];
  for (int k = start[node]; k < start[node + 1] && !e.multi_crossed; ++k) {
    for (int q = start[node]; q < k; ++q) e.multi_crossed |= cross[q].material == cross[k].material;
  }
  if (invalid(states[node]) || invalid(states[next])) {
    e.ridging = true;
    return e;
  }
  if (inconsistent_order(vox.line_states[level][axis][node], cross.begin() + start[node], cross.begin() + start[node + 1])) {
    e.ridging = true;
    return e;
  }
  const MaterialId a = material_of(states[node]), b = material_of(states[next]);
  if (a == b || a == kAir || b == kAir) return e;
  // Two liquids: T_A is where A's surface leaves A (first crossing of A from node), T_B where
  // B's surface begins (last crossing of B). Overlap (|P_A T_A| + |P_B T_B| > 2h) is a ridge,
  // a gap is a ditch.
  float ta = -1, tb = -1;
  for (int k = start[node]; k < start[node + 1]; ++k) {
    if (cross[k].material == a && ta < 0) ta = cross[k].t;
    if (cross[k].material == b) tb = cross[k].t;
  }
  if (ta < 0 || tb < 0 || ta > tb + kContactTolerance) {
    e.ridging = true;
  } else if (ta < tb) {
    e.ditching = true;
  }
  return e;
}

namespace {

// Edge classes on demand, each edge classified once, and the flood fill over them.
class EdgeTable {
 public:
  EdgeTable(const Srg& grid, const Voxelization& vox) : grid_(grid), vox_(vox) {}

  EdgeClass edge(const Ijk& lower, int axis) {
    const int a = grid_.find_node(kMeshLevel, lower);
    Ijk up = lower;
    ++up[axis];
    const int b = grid_.find_node(kMeshLevel, up);
    if (a < 0 || b < 0) return {};
    return classified(a, b, axis);
  }
  // The class of the edge from node a to its +axis neighbour b, computed once.
  EdgeClass classified(int a, int b, int axis) {
    auto& memo = memo_[axis];
    if (memo.empty()) memo.assign(grid_.node_count(kMeshLevel), 0);
    std::uint8_t& m = memo[a];
    if (!(m & kKnown)) {
      const EdgeClass e = classify_edge(vox_, a, b, axis);
      m = kKnown | (e.ridging ? 1 : 0) | (e.ditching ? 2 : 0) | (e.multi_crossed ? 4 : 0);
      ridging += e.ridging;
      ditching += e.ditching;
      multi_crossed += e.multi_crossed;
    }
    return {(m & 1) != 0, (m & 2) != 0, (m & 4) != 0};
  }
  // The four edges of a cell face (axis `a`, side s).
  template <class F>
  void face_edges(const Ijk& cell, int a, int s, F&& f) {
    const int u = (a + 1) % 3, w = (a + 2) % 3;
    for (int k = 0; k < 2; ++k) {
      Ijk p = cell;
      p[a] += s;
      p[w] += k;
      f(edge(p, u));
      p = cell;
      p[a] += s;
      p[u] += k;
      f(edge(p, w));
    }
  }
  bool cell_exists(const Ijk& c) const {
    for (int a = 0; a < 3; ++a) {
      if (c[a] < 0 || c[a] >= 2 * grid_.cells()[a]) return false;
    }
    return grid_.cell_level(grid_.cell_index({c[0] / 2, c[1] / 2, c[2] / 2})) >= kMeshLevel;
  }
  // Wherever a face between a marked and an unmarked cell has an invalid edge, the region
  // goes beyond it. Returns how often a needed cell lay outside the refined band.
  int flood(std::set<Ijk>& marked) {
    int blocked = 0;
    std::deque<Ijk> queue(marked.begin(), marked.end());
    while (!queue.empty()) {
      const Ijk cell = queue.front();
      queue.pop_front();
      for (int a = 0; a < 3; ++a) {
        for (int s = 0; s < 2; ++s) {
          Ijk nb = cell;
          nb[a] += s ? 1 : -1;
          if (marked.count(nb)) continue;
          bool simple = true;
          face_edges(cell, a, s, [&](const EdgeClass& e) { simple &= !e.ridging && !e.multi_crossed; });
          if (simple) continue;
          if (!cell_exists(nb)) {
            ++blocked;
            continue;
          }
          marked.insert(nb);
          queue.push_back(nb);
        }
      }
    }
    return blocked;
  }
  int ridging = 0, ditching = 0, multi_crossed = 0;

 private:
  const Srg& grid_;
  const Voxelization& vox_;
  static constexpr std::uint8_t kKnown = 8;
  std::array<std::vector<std::uint8_t>, 3> memo_;  // per axis and lower node: kKnown | class bits
};

}  // namespace

std::vector<Ijk> thin_neck_cells(const SurfaceMesh& mesh, const Srg& grid, const Voxelization& vox) {
  const auto& tris = mesh.triangles();
  const auto& pos = mesh.positions();
  // Connected components (through shared vertices) and their boxes in cell units.
  const std::vector<int> component = vertex_components(mesh);
  const MarkedCells lattice(grid.origin(), grid.spacing(kMeshLevel));
  auto cell_of = [&](const Vec3& p) { return lattice.cell_of(p); };
  std::map<int, std::pair<Ijk, Ijk>> box;  // component root -> cell range
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const Ijk c = cell_of(pos[v]);
    auto [it, inserted] = box.try_emplace(component[v], c, c);
    for (int a = 0; a < 3; ++a) {
      it->second.first[a] = std::min(it->second.first[a], c[a]);
      it->second.second[a] = std::max(it->second.second[a], c[a]);
    }
  }
  std::set<std::pair<Ijk, MaterialId>> candidates;
  for (const Triangle& t : tris) {
    const Ijk c = cell_of((pos[t.v[0]] + pos[t.v[1]] + pos[t.v[2]]) / 3.0);
    const auto& [lo, hi] = box.at(component[t.v[0]]);
    bool reaches_out = false;
    for (int a = 0; a < 3; ++a) reaches_out |= lo[a] < c[a] - 1 || hi[a] > c[a] + 1;
    if (reaches_out) candidates.insert({c, t.material});
  }
  std::vector<Ijk> out;
  for (const auto& [c, m] : candidates) {
    bool thin = true;
    for (int k = 0; k < 8 && thin; ++k) {
      const int n = grid.find_node(kMeshLevel, cell_corner(c, k));
      if (n < 0) {
        thin = false;
        break;
      }
      const NodeState& st = vox.states[kMeshLevel][n];
      thin = st.kind == NodeState::Kind::empty || (st.kind == NodeState::Kind::inside && st.material != m);
      // The cell's twelve edges, as the three leaving each of the corners they start from.
      for (int a = 0; a < 3 && thin; ++a) {
        if (k >> a & 1) continue;
        const auto& start = vox.start[kMeshLevel][a];
        for (int q = start[n]; q < start[n + 1]; ++q) thin &= vox.crossings[kMeshLevel][a][q].material != m;
      }
    }
    if (thin) out.push_back(c);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::vector<Ijk>> connected_regions(const std::vector<Ijk>& cells) {
  std::vector<std::vector<Ijk>> out;
  std::set<Ijk> left(cells.begin(), cells.end());
  while (!left.empty()) {
    std::vector<Ijk> region;
    std::deque<Ijk> q = {*left.begin()};
    left.erase(left.begin());
    while (!q.empty()) {
      const Ijk c = q.front();
      q.pop_front();
      region.push_back(c);
      for (int a = 0; a < 3; ++a) {
        for (int s : {-1, 1}) {
          Ijk nb = c;
          nb[a] += s;
          if (auto it = left.find(nb); it != left.end()) {
            left.erase(it);
            q.push_back(nb);
          }
        }
      }
    }
    std::sort(region.begin(), region.end());
    out.push_back(std::move(region));
  }
  return out;
}

std::vector<Ijk> grow_to_simple_faces(const Srg& grid, const Voxelization& vox, const std::vector<Ijk>& cells) {
  EdgeTable table(grid, vox);
  std::set<Ijk> marked(cells.begin(), cells.end());
  table.flood(marked);
  return {marked.begin(), marked.end()};
}

CellTestResult cell_test(const Srg& grid, const Voxelization& vox) {
  CellTestResult out;
  EdgeTable table(grid, vox);
  std::set<Ijk> marked;
  // Each edge once, from its lower node: a ridging edge makes its (up to) four cells complex.
  for (int c = 0; c < grid.cell_count(); ++c) out.cells_tested += grid.cell_level(c) >= kMeshLevel ? 8 : 0;
  for (int n = 0; n < grid.node_count(kMeshLevel); ++n) {
    const Ijk p = grid.node_coord(kMeshLevel, n);
    for (int a = 0; a < 3; ++a) {
      Ijk up = p;
      ++up[a];
      const int m = grid.find_node(kMeshLevel, up);
      if (m < 0 || !table.classified(n, m, a).ridging) continue;
      const int u = (a + 1) % 3, w = (a + 2) % 3;
      for (int d = 0; d < 4; ++d) {
        Ijk cell = p;
        cell[u] -= d & 1;
        cell[w] -= d >> 1;
        if (table.cell_exists(cell)) marked.insert(cell);
      }
    }
  }
  out.complex_cells.assign(marked.begin(), marked.end());
  out.blocked_by_band = table.flood(marked);
  out.ridging_edges = table.ridging;
  out.ditching_edges = table.ditching;
  out.multi_crossed_edges = table.multi_crossed;
  out.regions = connected_regions({marked.begin(), marked.end()});
  return out;
}

}  // namespace meniscus::tracker
