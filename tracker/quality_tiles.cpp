// Deterministic parallel sweeps of the edge operations (paper §7's quality pass, made parallel):
// the candidates go to cubic tiles by their first vertex, and the tiles of one of eight colours
// (the parities of their coordinates) run at once. Tiles of one colour are a tile apart, and
// each owns the vertices that lay within less than half a tile of it when the sweep began, so
// an operation whose every vertex read or written is owned by its tile cannot meet another
// running beside it. The outcome does not depend on the thread count or on scheduling: within
// a tile the candidates keep their order, the colours run in order, and what no tile owned
// whole runs afterwards, alone, in the candidates' order.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "tracker/quality_mesh.hpp"

namespace meniscus::tracker {
namespace {

constexpr double kTileSize = 12.0;  // in h; an operation reaches about four edges from its edge
constexpr double kReach = 0.45;     // the owned margin around a tile, in tiles (below one half)

using TileKey = std::array<int, 3>;

int colour_of(const TileKey& k) { return (k[0] & 1) | ((k[1] & 1) << 1) | ((k[2] & 1) << 2); }

// Where every vertex lay among the tiles when the sweep began: per axis the tile it is in, and
// the neighbour (-1 or +1) whose owned margin reaches it too, or 0. Ownership is fixed for the
// sweep, so it is a lock, not a geometric test: moving a vertex does not move its owner.
class Ownership {
 public:
  Ownership(const QualityMesh& q, double size) : tile_(q.pos.size()), side_(q.pos.size()) {
    tbb::parallel_for(0, static_cast<int>(q.pos.size()), [&](int v) {
      for (int a = 0; a < 3; ++a) {
        const double x = q.pos[v][a] / size, f = std::floor(x);
        tile_[v][a] = static_cast<int>(f);
        side_[v][a] = x - f <= kReach ? -1 : x - f >= 1 - kReach ? 1 : 0;
      }
    });
  }
  const TileKey& tile(int v) const { return tile_[v]; }
  /// Whether the tile `key` (of its colour) owns v.
  bool owns(const TileKey& key, int v) const {
    for (int a = 0; a < 3; ++a) {
      const int f = tile_[v][a];
      if (f != key[a] && (side_[v][a] == 0 || f + side_[v][a] != key[a])) return false;
    }
    return true;
  }

 private:
  std::vector<TileKey> tile_;
  std::vector<std::array<signed char, 3>> side_;
};

// Whether `key` owns a, b and their one-rings: what `wanted` may read.
bool owns_edge(const QualityMesh& q, const Ownership& own, const TileKey& key, int a, int b) {
  // Ownership first: another tile may be killing a vertex it owns.
  if (!own.owns(key, a) || !own.owns(key, b) || q.vert_dead[a] || q.vert_dead[b]) return false;
  for (int v : {a, b}) {
    for (int t : q.conn.triangles_at(v)) {
      for (int w : q.conn.triangle(t)) {
        if (!own.owns(key, w)) return false;
      }
    }
  }
  return true;
}

// Whether `key` owns every vertex an operation on edge {a, b} reads or writes: a, b and their
// twins, their one-rings and those vertices' twins, and every corner of the triangles at those
// (whose positions the normals and fold checks read). A vertex's incidence list and liveness
// are read only once it is known to be owned (twin ids never change in a sweep), so the check
// itself never reads what another tile writes.
bool owns_footprint(const QualityMesh& q, const Ownership& own, const TileKey& key, int a, int b,
                    std::vector<int>& near) {
  const auto mine = [&](int v) { return own.owns(key, v) && !q.vert_dead[v]; };
  near.assign({a, b});
  for (int v : {a, b}) {
    if (q.twins.of(v) >= 0) near.push_back(q.twins.of(v));
  }
  for (size_t i = 0, seeds = near.size(); i < seeds; ++i) {
    if (!mine(near[i])) return false;
    for (int t : q.conn.triangles_at(near[i])) {
      for (int w : q.conn.triangle(t)) near.push_back(w);
    }
  }
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  for (size_t i = 0, ring = near.size(); i < ring; ++i) {
    const int twin = q.twins.of(near[i]);
    if (!mine(near[i]) || (twin >= 0 && !mine(twin))) return false;
    if (twin >= 0) near.push_back(twin);
  }
  for (int v : near) {
    for (int t : q.conn.triangles_at(v)) {
      for (int w : q.conn.triangle(t)) {
        if (!mine(w)) return false;
      }
    }
  }
  return true;
}

// The tiles that hold candidates, in key order (z, y, x), each with its candidates in order.
struct Tiles {
  std::vector<TileKey> keys;
  std::vector<std::vector<int>> work;
};

Tiles group_by_tile(const Ownership& own, std::span<const std::pair<int, int>> edges) {
  Tiles tiles;
  if (edges.empty()) return tiles;
  TileKey lo = own.tile(edges[0].first), hi = lo;
  for (const auto& e : edges) {
    const TileKey& k = own.tile(e.first);
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], k[a]), hi[a] = std::max(hi[a], k[a]);
  }
  const long nx = hi[0] - lo[0] + 1, ny = hi[1] - lo[1] + 1, nz = hi[2] - lo[2] + 1;
  const auto slot = [&](const TileKey& k) { return ((k[2] - lo[2]) * ny + (k[1] - lo[1])) * nx + (k[0] - lo[0]); };
  std::vector<int> tile_at(static_cast<size_t>(nx * ny * nz), -1);
  for (const auto& e : edges) tile_at[slot(own.tile(e.first))] = 0;
  for (long s = 0; s < nx * ny * nz; ++s) {
    if (tile_at[s] < 0) continue;
    tile_at[s] = static_cast<int>(tiles.keys.size());
    tiles.keys.push_back({static_cast<int>(lo[0] + s % nx), static_cast<int>(lo[1] + s / nx % ny),
                          static_cast<int>(lo[2] + s / (nx * ny))});
  }
  tiles.work.resize(tiles.keys.size());
  for (size_t i = 0; i < edges.size(); ++i) tiles.work[tile_at[slot(own.tile(edges[i].first))]].push_back(static_cast<int>(i));
  return tiles;
}

}  // namespace

void sweep_edges_in_tiles(QualityMesh& q, std::span<const std::pair<int, int>> edges, const EdgeTest& wanted,
                          const EdgeOperation& op) {
  if (!q.o.tiles) {
    for (const auto& [a, b] : edges) {
      if (wanted(a, b, q.stats)) op(a, b, q.stats);
    }
    return;
  }
  const Ownership own(q, kTileSize * q.o.h);
  const Tiles tiles = group_by_tile(own, edges);
  std::vector<MeshQualityStats> stats(tiles.keys.size());
  std::vector<std::vector<int>> deferred(tiles.keys.size());
  const auto run_tile = [&](int t) {
    std::vector<int> near;
    const TileKey& key = tiles.keys[t];
    for (int i : tiles.work[t]) {
      const auto [a, b] = edges[i];
      if (!owns_edge(q, own, key, a, b)) {
        deferred[t].push_back(i);
      } else if (wanted(a, b, stats[t])) {
        if (owns_footprint(q, own, key, a, b, near)) {
          op(a, b, stats[t]);
        } else {
          deferred[t].push_back(i);
        }
      }
    }
  };
  for (int colour = 0; colour < 8; ++colour) {
    std::vector<int> of_colour;
    for (size_t t = 0; t < tiles.keys.size(); ++t) {
      if (colour_of(tiles.keys[t]) == colour) of_colour.push_back(static_cast<int>(t));
    }
    // A test's after_operation callback sees the whole mesh: tiles one at a time then (the same
    // outcome, since tiles of one colour share nothing).
    if (q.o.after_operation) {
      for (int t : of_colour) run_tile(t);
    } else {
      tbb::parallel_for(0, static_cast<int>(of_colour.size()), [&](int i) { run_tile(of_colour[i]); });
    }
  }
  for (const MeshQualityStats& s : stats) q.stats += s;
  std::vector<int> rest;
  for (const auto& d : deferred) rest.insert(rest.end(), d.begin(), d.end());
  std::sort(rest.begin(), rest.end());
  for (int i : rest) {
    if (wanted(edges[i].first, edges[i].second, q.stats)) op(edges[i].first, edges[i].second, q.stats);
  }
}

}  // namespace meniscus::tracker
