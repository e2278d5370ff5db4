// Multi-material marching cubes (paper §6.1, type-1 and type-2 remeshing, and RLS contouring).
// The per-cell polygons are derived in code from per-face segment rules: each cube face is
// decided once, by a rule that depends on the corner codes only, never on which material is
// being contoured, so neighbouring cells agree on every shared face and the passes for two
// materials A and B give exactly coincident (oppositely oriented) copies of their interface.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace meniscus::tracker {

/// Cube corners: corner c sits at offset (c & 1, c >> 1 & 1, c >> 2 & 1).
/// Cube edges: 12, each joining two corners that differ in one bit.
struct CubeTopology {
  std::array<std::array<int, 2>, 12> edge_corners;  ///< edge -> (corner a, corner b), a < b
  std::array<std::array<int, 4>, 6> face_corners;   ///< counter-clockwise seen from outside
  std::array<std::array<int, 4>, 6> face_edges;     ///< edge between face corners i and i+1
  int edge_of(int a, int b) const;
};
const CubeTopology& cube_topology();

/// A closed polygon of cube-edge ids; its right-hand normal points out of the material.
struct CubeLoop {
  std::array<std::int8_t, 12> edges;
  int size = 0;
};

/// Loops of the surface of material `x` in a cube whose corners carry `codes` (material ids
/// or region codes); `x` is inside at corners whose code equals x. Returns the loop count.
int contour_cube(const std::array<int, 8>& codes, int x, std::array<CubeLoop, 6>& loops);

/// Index that triangulate_loop uses for a loop's centre: the mean of its vertices, summed in
/// ascending key order so that every pass over the same loop puts it at the same point.
constexpr int kLoopCentre = 12;

/// Triangulates a loop so that the two passes over a shared interface produce the same
/// triangles reversed: three or four vertices as a fan from the vertex with the smallest `key`
/// (a global vertex id); longer loops as a fan around their centre (kLoopCentre), because a
/// fan from one vertex can put a diagonal into a cube face, where the neighbouring cell's loop
/// can put the same diagonal, and the surfaces would share an edge three or four times.
void triangulate_loop(const CubeLoop& loop, const std::array<std::int64_t, 12>& key_of_edge,
                      std::vector<std::array<std::int8_t, 3>>& triangles);

/// The loop's edges in ascending key order (the summation order of its centre).
std::vector<int> edges_by_key(const CubeLoop& loop, const std::array<std::int64_t, 12>& key_of_edge);

}  // namespace meniscus::tracker
