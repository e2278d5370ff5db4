// Mesh stitching (paper §6.1, Alg. 1 line 13, after the subdivision stitching of [32]): the new
// per-material polygons inside the marked cells are sewn to the clipped S along the boundary
// faces. Each polygon segment that lies on a boundary face is replaced by the polyline of S's
// open boundary between the same two stencil points, so the result has no holes and no
// T-junctions. Where S's boundary does not match (a closed curve inside a face, a face whose
// crossings S connects the other way), the caller grows the region and tries again; as the
// last resort the remaining holes are triangulated.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "tracker/marked_cells.hpp"
#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

/// The open boundary of the clipped S: its boundary half-edges and, per lattice edge and
/// material, the vertex where S crosses that edge (the stencil point of a boundary edge).
class OpenBoundary {
 public:
  /// `cut`: the triangles that can hold boundary edges; `near`: them and every triangle across
  /// an edge from them (ClipResult::cut and ::near).
  OpenBoundary(const SurfaceMesh& clipped, const std::vector<int>& near, const std::vector<int>& cut,
               const MarkedCells& cells);
  /// The vertex of material m on lattice edge `edge_id`; -1 if none, -2 if ambiguous.
  int vertex_on_edge(std::uint64_t edge_id, MaterialId m) const;
  /// Whether vertex v lies on a lattice line (an end point of a face polyline).
  bool on_lattice_line(int v) const;

  struct HalfEdge {
    int from, to, triangle;
  };
  const std::vector<HalfEdge>& half_edges() const { return half_edges_; }
  /// Indices into half_edges() leaving vertex v.
  const std::vector<int>& leaving(int v) const;

 private:
  std::vector<HalfEdge> half_edges_;
  std::unordered_map<int, std::vector<int>> leaving_;
  std::unordered_map<std::uint64_t, int> on_edge_;  // edge_id * 64 + material -> vertex
  std::vector<char> on_line_;
};

/// A polygon of new surface for one material, its right-hand normal out of the material.
/// Segment i runs from vertices[i] to vertices[i + 1] (cyclic); faces[i] >= 0 when it lies
/// on the boundary face of marked cell `cells[i]` with cube face index faces[i] (2 axis + side).
struct PatchPolygon {
  MaterialId material = kAir;
  std::vector<int> vertices;
  std::vector<std::int8_t> faces;
  std::vector<Ijk> cells;
};

struct StitchResult {
  std::vector<Ijk> grow;  ///< unmarked cells whose marking would let the stitch close
  int holes_filled = 0;   ///< holes triangulated as the last resort
  int unmatched = 0;      ///< segments and boundary half-edges that did not match
};

/// Adds the polygons to `mesh` (the clipped S plus the polygons' new vertices), sewing their
/// boundary segments to S's open boundary. With `fill_holes`, what does not match is closed
/// by triangulating the holes that remain.
StitchResult stitch(SurfaceMesh& mesh, const OpenBoundary& boundary, const std::vector<PatchPolygon>& polygons,
                    const MarkedCells& cells, bool fill_holes);

/// Triangulates every hole of every material's mesh (a fan from the hole's centroid), except
/// holes through a vertex that `keep_open` flags (a patch's own rim). Returns the number filled.
int fill_mesh_holes(SurfaceMesh& mesh, const std::vector<char>* keep_open = nullptr);

}  // namespace meniscus::tracker
