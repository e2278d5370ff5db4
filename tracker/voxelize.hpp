// Voxelization of S by grid scanning (paper §5.1): rays along every grid line of each SRG level
// and each axis meet the triangles whose projection holds the line; a state queue of
// (material, counter) pairs, updated at each crossing, is stored at every node the ray passes.
// Cost is linear in triangles plus grid lines and independent of the number of materials.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "tracker/srg.hpp"
#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

/// The state of a node after scanning (§5.1).
struct NodeState {
  enum class Kind : std::uint8_t {
    empty,               ///< outside every material's mesh
    inside,              ///< exactly one member (m, 1): inside liquid m
    self_intersecting,   ///< one member (m, n), n != 1: overlapping or inside-out surfaces of m
    intra_intersecting,  ///< two or more members: surfaces of different materials intersect
  };
  Kind kind = Kind::empty;
  MaterialId material = kAir;  ///< inside / self-intersecting: m; intra: the smallest member's m
  std::int16_t counter = 0;    ///< inside / self-intersecting: n; intra: the member count
  bool operator==(const NodeState&) const = default;
};

/// A crossing of S with the grid edge from a node to its +axis neighbour at the same level.
struct EdgeCrossing {
  float t;            ///< position along the edge, 0 at the lower node, in [0, 1)
  MaterialId material;
  std::int8_t sign;   ///< +1 entering the material along +axis, -1 leaving
  int triangle;
};

struct Voxelization {
  /// Node states per level, from the x-axis scan (the y and z scans must agree; see below).
  std::array<std::vector<NodeState>, Srg::kLevels> states;
  /// Crossings per level and axis in CSR form, keyed by the edge's lower node:
  /// crossings[l][a][start[l][a][i] .. start[l][a][i + 1]) sorted by t.
  std::array<std::array<std::vector<int>, 3>, Srg::kLevels> start;
  std::array<std::array<std::vector<EdgeCrossing>, 3>, Srg::kLevels> crossings;
  /// Nodes whose state differs between the three axes' scans (0 for a valid closed S).
  int axis_disagreements = 0;
  /// Refined levels (2h and h) only: each node's state as the scan along each axis saw it
  /// (axis 0 is `states`). A node on a surface can be on one side for one scan and on the other
  /// for another; along an edge, that axis's state agrees with the edge's crossings.
  std::array<std::array<std::vector<NodeState>, 3>, Srg::kLevels> line_states;
  int triangles_tested = 0;  ///< ray-triangle candidate tests, for the cost figures
};

/// Scans S on the levels from `from_level` up (the coarser ones stay empty) and every axis.
/// Crossings are counted exactly once also where a grid line passes through a triangle's edge
/// or vertex: the 2D inside tests use a symbolic perturbation of the line's position that the
/// two triangles at a shared edge evaluate identically. Lines are scanned in parallel; the
/// result does not depend on the thread count.
Voxelization voxelize(const SurfaceMesh& mesh, const Srg& grid, int from_level = 0);

/// Whether the line through (pu, pw) in the plane of axes (a+1)%3, (a+2)%3 passes inside the
/// projected triangle (vertex ids decide the symbolic perturbation). Returns +1 or -1 with
/// the projected orientation (the sign of the normal's axis component), 0 if outside.
int line_hits_triangle(const std::array<Vec3, 3>& p, const std::array<int, 3>& ids, int axis, double pu,
                       double pw);

}  // namespace meniscus::tracker
