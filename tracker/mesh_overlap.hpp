// How much the materials of S overlap: the nodes of a grid of spacing h/2 near S that lie
// inside two or more materials (voxelization's intra-intersecting state), and how many of them
// lie deeper than `depth` inside (farther than that from every surface). Contact copies that
// coincide, or cross by round-off, give no deep nodes; a mesh pushed into another does.
#pragma once

#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

struct MeshOverlap {
  int nodes = 0;      ///< inside two or more materials
  int deep = 0;       ///< of those, farther than `depth` from every surface
  double volume = 0;  ///< nodes times (h/2)^3
};

/// The grid covers `domain` (S must lie inside it).
MeshOverlap measure_overlap(const SurfaceMesh& mesh, const Aabb& domain, double h, double depth);

}  // namespace meniscus::tracker
