// Edge-wise cell test on the mesh level (2h) and the flood fill to simple region boundaries.
#include "tracker/cell_test.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <set>

namespace meniscus::tracker {
namespace {

constexpr int kMeshLevel = 1;

bool invalid(const NodeState& s) {
  return s.kind == NodeState::Kind::self_intersecting || s.kind == NodeState::Kind::intra_intersecting;
}

MaterialId material_of(const NodeState& s) { return s.kind == NodeState::Kind::empty ? kAir : s.material; }

}  // namespace

EdgeClass classify_edge(const Voxelization& vox, int node, int next, int axis) {
  EdgeClass e;
  const auto& states = vox.states[kMeshLevel];
  const auto& start = vox.start[kMeshLevel][axis];
  const auto& cross = vox.crossings[kMeshLevel][axis];
  std::map<MaterialId, int> count;
  for (int k = start[node]; k < start[node + 1]; ++k) ++count[cross[k].material];
  for (const auto& [m, n] : count) e.multi_crossed |= n > 1;
  if (invalid(states[node]) || invalid(states[next])) {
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
  if (ta < 0 || tb < 0 || ta > tb) {
    e.ridging = true;
  } else if (ta < tb) {
    e.ditching = true;
  }
  return e;
}

CellTestResult cell_test(const Srg& grid, const Voxelization& vox) {
  CellTestResult out;
  auto node_at = [&](const Ijk& p) { return grid.find_node(kMeshLevel, p); };
  auto cell_exists = [&](const Ijk& c) {
    for (int a = 0; a < 3; ++a) {
      if (c[a] < 0 || c[a] >= 2 * grid.cells()[a]) return false;
    }
    return grid.cell_level(grid.cell_index({c[0] / 2, c[1] / 2, c[2] / 2})) >= kMeshLevel;
  };
  // Classify each edge once: keyed by (lower node, axis).
  std::map<std::pair<int, int>, EdgeClass> memo;
  auto edge = [&](const Ijk& lower, int axis) -> EdgeClass {
    const int a = node_at(lower);
    Ijk up = lower;
    ++up[axis];
    const int b = node_at(up);
    if (a < 0 || b < 0) return {};
    auto [it, inserted] = memo.try_emplace({a, axis});
    if (inserted) {
      it->second = classify_edge(vox, a, b, axis);
      out.ridging_edges += it->second.ridging;
      out.ditching_edges += it->second.ditching;
      out.multi_crossed_edges += it->second.multi_crossed;
    }
    return it->second;
  };
  // The four edges of a cell face (axis `a`, side s), and all twelve edges of a cell.
  auto face_edges = [&](const Ijk& cell, int a, int s, auto&& f) {
    const int u = (a + 1) % 3, w = (a + 2) % 3;
    for (int k = 0; k < 2; ++k) {
      Ijk p = cell;
      p[a] += s;
      p[w] += k;
      f(p, u);
      p = cell;
      p[a] += s;
      p[u] += k;
      f(p, w);
    }
  };
  std::set<Ijk> marked;
  for (int c = 0; c < grid.cell_count(); ++c) {
    if (grid.cell_level(c) < kMeshLevel) continue;
    const Ijk bc = grid.cell_coord(c);
    for (int sub = 0; sub < 8; ++sub) {
      const Ijk cell = {2 * bc[0] + (sub & 1), 2 * bc[1] + (sub >> 1 & 1), 2 * bc[2] + (sub >> 2 & 1)};
      ++out.cells_tested;
      bool complex = false;
      for (int a = 0; a < 3 && !complex; ++a) {
        face_edges(cell, a, 0, [&](const Ijk& p, int axis) { complex |= edge(p, axis).ridging; });
        face_edges(cell, a, 1, [&](const Ijk& p, int axis) { complex |= edge(p, axis).ridging; });
      }
      if (complex) marked.insert(cell);
    }
  }
  out.complex_cells.assign(marked.begin(), marked.end());

  // Flood fill: wherever a face between a marked and an unmarked cell has an invalid edge,
  // the region must go beyond it.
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
        face_edges(cell, a, s, [&](const Ijk& p, int axis) {
          const EdgeClass e = edge(p, axis);
          simple &= !e.ridging && !e.multi_crossed;
        });
        if (simple) continue;
        if (!cell_exists(nb)) {
          ++out.blocked_by_band;
          continue;
        }
        marked.insert(nb);
        queue.push_back(nb);
      }
    }
  }
  // Regions: 6-connected components, found in sorted order.
  std::set<Ijk> left = marked;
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
    out.regions.push_back(std::move(region));
  }
  return out;
}

}  // namespace meniscus::tracker
