// Face-rule marching cubes: segments per face, chained into loops around the cube.
#include "tracker/marching_cubes.hpp"

#include <algorithm>

#include "base/check.hpp"

namespace meniscus::tracker {
namespace {

CubeTopology make_topology() {
  CubeTopology t;
  int e = 0;
  for (int a = 0; a < 8; ++a) {
    for (int bit = 1; bit < 8; bit <<= 1) {
      if (!(a & bit)) t.edge_corners[e++] = {a, a | bit};
    }
  }
  int f = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;  // e_u x e_w = e_axis
    for (int side = 0; side < 2; ++side) {
      const int base = side << axis;
      std::array<int, 4> c = {base, base | (1 << u), base | (1 << u) | (1 << w), base | (1 << w)};
      if (side == 0) std::swap(c[1], c[3]);  // counter-clockwise seen along -e_axis
      t.face_corners[f] = c;
      for (int i = 0; i < 4; ++i) t.face_edges[f][i] = t.edge_of(c[i], c[(i + 1) % 4]);
      ++f;
    }
  }
  return t;
}

}  // namespace

int CubeTopology::edge_of(int a, int b) const {
  if (a > b) std::swap(a, b);
  for (int e = 0; e < 12; ++e) {
    if (edge_corners[e][0] == a && edge_corners[e][1] == b) return e;
  }
  return -1;
}

const CubeTopology& cube_topology() {
  static const CubeTopology t = make_topology();
  return t;
}

int contour_cube(const std::array<int, 8>& codes, int x, std::array<CubeLoop, 6>& loops) {
  const CubeTopology& t = cube_topology();
  // next[e]: the edge where the surface continues after crossing edge e (one segment per
  // face starts at each crossing, so chaining is unique).
  std::array<int, 12> next;
  next.fill(-1);
  for (int f = 0; f < 6; ++f) {
    const auto& c = t.face_corners[f];
    std::array<bool, 4> in;
    for (int i = 0; i < 4; ++i) in[i] = codes[c[i]] == x;
    // Walking counter-clockwise, an "exit" edge goes inside -> outside, an "entry" the reverse.
    std::array<int, 4> exits, entries;
    int n_exit = 0, n_entry = 0;
    for (int i = 0; i < 4; ++i) {
      if (in[i] && !in[(i + 1) % 4]) exits[n_exit++] = i;
      if (!in[i] && in[(i + 1) % 4]) entries[n_entry++] = i;
    }
    if (n_exit == 0) continue;
    bool connect = true;  // whether x's two diagonal corners are joined across the face
    if (n_exit == 2) {
      // Ambiguous face: inside corners i and i+2. Joined if x is the only diagonal pair, or
      // the larger code of two pairs; the other material's pass makes the opposite choice.
      const int i0 = in[0] ? 0 : 1;
      const int o1 = codes[c[(i0 + 1) % 4]], o2 = codes[c[(i0 + 3) % 4]];
      connect = o1 != o2 || x > o1;
    }
    for (int k = 0; k < n_exit; ++k) {
      const int ex = exits[k];
      // Joined: the exit meets the next entry counter-clockwise; separated: the previous one.
      int best = -1;
      for (int m = 0; m < n_entry; ++m) {
        const int d = (entries[m] - ex + 4) % 4;
        if (best < 0) best = m;
        const int db = (entries[best] - ex + 4) % 4;
        if (connect ? d < db : d > db) best = m;
      }
      next[t.face_edges[f][ex]] = t.face_edges[f][entries[best]];
    }
  }
  int count = 0;
  std::array<bool, 12> used{};
  for (int e = 0; e < 12; ++e) {
    if (next[e] < 0 || used[e]) continue;
    CubeLoop& loop = loops[count++];
    loop.size = 0;
    for (int cur = e; !used[cur]; cur = next[cur]) {
      MENISCUS_CHECK(next[cur] >= 0, "marching cubes loop does not close");
      used[cur] = true;
      loop.edges[loop.size++] = static_cast<std::int8_t>(cur);
    }
    // The face segments run with x on their left seen from outside the cube, which makes the
    // loop turn clockwise seen from outside x: reverse it so its normal points out of x.
    std::reverse(loop.edges.begin(), loop.edges.begin() + loop.size);
  }
  return count;
}

void triangulate_loop(const CubeLoop& loop, const std::array<std::int64_t, 12>& key_of_edge,
                      std::vector<std::array<std::int8_t, 3>>& triangles) {
  if (loop.size > 4) {
    for (int i = 0; i < loop.size; ++i) {
      triangles.push_back({loop.edges[i], loop.edges[(i + 1) % loop.size], static_cast<std::int8_t>(kLoopCentre)});
    }
    return;
  }
  int start = 0;
  for (int i = 1; i < loop.size; ++i) {
    if (key_of_edge[loop.edges[i]] < key_of_edge[loop.edges[start]]) start = i;
  }
  for (int i = 1; i + 1 < loop.size; ++i) {
    triangles.push_back({loop.edges[start], loop.edges[(start + i) % loop.size],
                         loop.edges[(start + i + 1) % loop.size]});
  }
}

std::vector<int> edges_by_key(const CubeLoop& loop, const std::array<std::int64_t, 12>& key_of_edge) {
  std::vector<int> e(loop.edges.begin(), loop.edges.begin() + loop.size);
  std::sort(e.begin(), e.end(), [&](int a, int b) { return key_of_edge[a] < key_of_edge[b]; });
  return e;
}

}  // namespace meniscus::tracker
