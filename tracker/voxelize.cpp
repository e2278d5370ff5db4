// Grid-scanning voxelization (§5.1): per axis, triangles binned by their projection; per grid
// line, the crossings sorted along the line and swept through the state queue.
#include "tracker/voxelize.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "base/check.hpp"

namespace meniscus::tracker {
namespace {

// Sign of the 2D orientation of (U, V, P) with P moved by (eps, eps^2), eps -> 0: where the
// plain orientation is zero, its derivatives decide (simulation of simplicity), so no point is
// ever on an edge.
int perturbed_sign(double uu, double uw, double vu, double vw, double pu, double pw) {
  const double o = (vu - uu) * (pw - uw) - (vw - uw) * (pu - uu);
  if (o > 0) return 1;
  if (o < 0) return -1;
  if (vw != uw) return uw > vw ? 1 : -1;  // d o / d pu = -(vw - uw)
  if (vu != uu) return vu > uu ? 1 : -1;  // d o / d pw = vu - uu
  return 0;
}

using Queue = std::vector<std::pair<MaterialId, int>>;

NodeState state_of(const Queue& q) {
  NodeState s;
  if (q.empty()) return s;
  s.material = q[0].first;
  if (q.size() > 1) {
    // The members do not depend on the scan direction, their order does: report the smallest.
    for (const auto& m : q) s.material = std::min(s.material, m.first);
    s.kind = NodeState::Kind::intra_intersecting;
    s.counter = static_cast<std::int16_t>(q.size());
  } else {
    s.kind = q[0].second == 1 ? NodeState::Kind::inside : NodeState::Kind::self_intersecting;
    s.counter = static_cast<std::int16_t>(q[0].second);
  }
  return s;
}

void apply(Queue& q, MaterialId m, int n) {
  for (size_t i = 0; i < q.size(); ++i) {
    if (q[i].first != m) continue;
    q[i].second += n;
    if (q[i].second == 0) q.erase(q.begin() + i);
    return;
  }
  q.push_back({m, n});
}

// Triangles binned by their projection onto the plane of axes u, w (CSR).
struct ProjectedBins {
  double cell;
  Vec3 origin;
  int u, w, nu, nw;
  std::vector<int> start, items;

  int bin(double pu, double pw) const {
    const int iu = std::clamp(static_cast<int>(std::floor((pu - origin[u]) / cell)), 0, nu - 1);
    const int iw = std::clamp(static_cast<int>(std::floor((pw - origin[w]) / cell)), 0, nw - 1);
    return iw * nu + iu;
  }
};

// In parallel: each triangle's bin range, counts and fill by atomics, then every bin sorted,
// so the bins are those a serial fill makes.
ProjectedBins bin_triangles(const SurfaceMesh& mesh, const Srg& grid, int axis) {
  ProjectedBins b;
  b.u = (axis + 1) % 3, b.w = (axis + 2) % 3;
  b.cell = 2 * grid.h();
  b.origin = grid.origin();
  b.nu = grid.cells()[b.u] * 2 + 1;
  b.nw = grid.cells()[b.w] * 2 + 1;
  const size_t bins = size_t(b.nu) * b.nw;
  const auto& pos = mesh.positions();
  const int nt = mesh.triangle_count();
  std::vector<std::array<int, 2>> range(nt, {-1, -1});
  tbb::parallel_for(0, nt, [&](int t) {
    const auto& v = mesh.triangles()[t].v;
    double lu = pos[v[0]][b.u], hu = lu, lw = pos[v[0]][b.w], hw = lw;
    for (int k = 1; k < 3; ++k) {
      lu = std::min(lu, pos[v[k]][b.u]), hu = std::max(hu, pos[v[k]][b.u]);
      lw = std::min(lw, pos[v[k]][b.w]), hw = std::max(hw, pos[v[k]][b.w]);
    }
    if (std::isfinite(lu + hu + lw + hw)) range[t] = {b.bin(lu, lw), b.bin(hu, hw)};
  });
  auto for_bins = [&](int t, auto&& f) {
    const auto [b0, b1] = range[t];
    if (b0 < 0) return;
    for (int iw = b0 / b.nu; iw <= b1 / b.nu; ++iw) {
      for (int iu = b0 % b.nu; iu <= b1 % b.nu; ++iu) f(size_t(iw) * b.nu + iu);
    }
  };
  std::vector<std::atomic<int>> count(bins + 1);
  tbb::parallel_for(0, nt, [&](int t) { for_bins(t, [&](size_t k) { count[k + 1].fetch_add(1, std::memory_order_relaxed); }); });
  b.start.assign(bins + 1, 0);
  for (size_t k = 0; k < bins; ++k) b.start[k + 1] = b.start[k] + count[k + 1].load(std::memory_order_relaxed);
  b.items.resize(b.start.back());
  for (size_t k = 0; k < bins; ++k) count[k].store(b.start[k], std::memory_order_relaxed);
  tbb::parallel_for(0, nt, [&](int t) {
    for_bins(t, [&](size_t k) { b.items[count[k].fetch_add(1, std::memory_order_relaxed)] = t; });
  });
  tbb::parallel_for(size_t(0), bins, [&](size_t k) { std::sort(b.items.begin() + b.start[k], b.items.begin() + b.start[k + 1]); });
  return b;
}

struct Hit {
  double coord;
  int triangle;
  MaterialId material;
  int sign;
  bool operator<(const Hit& o) const { return std::tie(coord, triangle) < std::tie(o.coord, o.triangle); }
};

}  // namespace

int line_hits_triangle(const std::array<Vec3, 3>& p, const std::array<int, 3>& ids, int axis, double pu,
                       double pw) {
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  int s[3];
  for (int k = 0; k < 3; ++k) {
    const int x = k, y = (k + 1) % 3;
    // Evaluate each edge in one canonical direction, so that the two triangles at a shared
    // edge get exactly opposite answers.
    s[k] = ids[x] < ids[y] ? perturbed_sign(p[x][u], p[x][w], p[y][u], p[y][w], pu, pw)
                           : -perturbed_sign(p[y][u], p[y][w], p[x][u], p[x][w], pu, pw);
    if (s[k] == 0) return 0;
  }
  return s[0] == s[1] && s[1] == s[2] ? s[0] : 0;
}

namespace {

constexpr std::uint64_t kCoordMask = 0x1fffff;  // 21 bits of a coordinate in a line-order key

// One level's scan along one axis. Lines are independent: each is scanned on its own (in
// parallel), and their edge crossings are joined in line order, so the result does not depend
// on the thread count.
void scan_level(const SurfaceMesh& mesh, const Srg& grid, const ProjectedBins& bins, int axis, int l,
                Voxelization& out) {
  const auto& pos = mesh.positions();
  const auto& tris = mesh.triangles();
  const int u = bins.u, w = bins.w;
  const int n = grid.node_count(l);
  const double s = grid.spacing(l);
  // Nodes in line order: by (w, u) coordinates, then along the axis (keys are unique, and the
  // scan reads a node's coordinates back from its key).
  std::vector<std::pair<std::uint64_t, int>> order(n);
  tbb::parallel_for(0, n, [&](int i) {
    const Ijk c = grid.node_coord(l, i);
    order[i] = {(std::uint64_t(c[w]) << 42) | (std::uint64_t(c[u]) << 21) | std::uint64_t(c[axis]), i};
  });
  tbb::parallel_sort(order.begin(), order.end());
  std::vector<int> line_first;
  for (int k = 0; k < n; ++k) {
    if (k == 0 || (order[k].first >> 21) != (order[k - 1].first >> 21)) line_first.push_back(k);
  }
  line_first.push_back(n);
  if (axis == 0) out.states[l].assign(n, {});
  if (l >= Srg::kMeshLevel) out.line_states[l][axis].assign(n, {});
  const int lines = static_cast<int>(line_first.size()) - 1;
  std::vector<std::vector<std::pair<int, EdgeCrossing>>> line_hits(lines);
  std::atomic<int> tested{0}, disagreements{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, lines, 8), [&](const tbb::blocked_range<int>& r) {
    std::vector<Hit> hits;
    Queue queue;
    int my_tested = 0, my_disagreements = 0;
    for (int line = r.begin(); line != r.end(); ++line) {
      const int first = line_first[line], last = line_first[line + 1];
      const std::uint64_t key = order[first].first;
      const double pu = grid.origin()[u] + s * double((key >> 21) & kCoordMask);
      const double pw = grid.origin()[w] + s * double(key >> 42);
      hits.clear();
      const int b = bins.bin(pu, pw);
      for (int k = bins.start[b]; k < bins.start[b + 1]; ++k) {
        const int t = bins.items[k];
        const auto& v = tris[t].v;
        const std::array<Vec3, 3> p = {pos[v[0]], pos[v[1]], pos[v[2]]};
        ++my_tested;
        const int hit = line_hits_triangle(p, v, axis, pu, pw);
        if (!hit) continue;
        // Where the line pierces the plane: barycentric weights from the 2D areas.
        auto area = [&](const Vec3& a, const Vec3& bb) {
          return (a[u] - pu) * (bb[w] - pw) - (a[w] - pw) * (bb[u] - pu);
        };
        const double a0 = area(p[1], p[2]), a1 = area(p[2], p[0]), a2 = area(p[0], p[1]);
        const double sum = a0 + a1 + a2;
        const double coord = sum != 0 ? (a0 * p[0][axis] + a1 * p[1][axis] + a2 * p[2][axis]) / sum
                                      : (p[0][axis] + p[1][axis] + p[2][axis]) / 3;
        // Normal's axis component > 0 (counter-clockwise projection): the ray leaves.
        hits.push_back({coord, t, tris[t].material, hit > 0 ? -1 : 1});
      }
      std::sort(hits.begin(), hits.end());
      queue.clear();
      size_t h = 0;
      for (int k = first; k < last; ++k) {
        const int node = order[k].second;
        const std::uint64_t along = order[k].first & kCoordMask;
        const double x = grid.origin()[axis] + s * double(along);
        for (; h < hits.size() && hits[h].coord < x; ++h) apply(queue, hits[h].material, hits[h].sign);
        const NodeState st = state_of(queue);
        if (l >= Srg::kMeshLevel) out.line_states[l][axis][node] = st;
        if (axis == 0) {
          out.states[l][node] = st;
        } else if (!(out.states[l][node] == st)) {
          ++my_disagreements;
        }
        // Crossings on the edge to the next node, if it is the +axis neighbour.
        if (k + 1 < last && (order[k + 1].first & kCoordMask) == along + 1) {
          for (size_t j = h; j < hits.size() && hits[j].coord < x + s; ++j) {
            line_hits[line].push_back({node, {static_cast<float>((hits[j].coord - x) / s), hits[j].material,
                                              static_cast<std::int8_t>(hits[j].sign), hits[j].triangle}});
          }
        }
      }
    }
    tested += my_tested;
    disagreements += my_disagreements;
  });
  out.triangles_tested += tested;
  out.axis_disagreements += disagreements;
  // CSR by lower node; within an edge, the order along the line is kept.
  auto& start = out.start[l][axis];
  auto& cross = out.crossings[l][axis];
  start.assign(n + 1, 0);
  for (const auto& lh : line_hits) {
    for (const auto& e : lh) ++start[e.first + 1];
  }
  for (int i = 0; i < n; ++i) start[i + 1] += start[i];
  cross.resize(start[n]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (const auto& lh : line_hits) {
    for (const auto& e : lh) cross[fill[e.first]++] = e.second;
  }
}

}  // namespace

Voxelization voxelize(const SurfaceMesh& mesh, const Srg& grid, int from_level) {
  Voxelization out;
  for (int axis = 0; axis < 3; ++axis) {
    const ProjectedBins bins = bin_triangles(mesh, grid, axis);
    for (int l = from_level; l < Srg::kLevels; ++l) scan_level(mesh, grid, bins, axis, l, out);
  }
  return out;
}

}  // namespace meniscus::tracker
