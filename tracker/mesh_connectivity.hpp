// Connectivity of S in one place (DESIGN.md): vertex -> triangles, the triangles of an edge,
// one-rings and fans, boundary half-edges and loops, components, local validation around
// changed vertices, and an edit journal that commits or rolls back a local patch. Remeshing,
// stitching, the quality operations, pinching, validation, debris and neck detection use it.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

/// The triangles on an undirected edge {a, b}: `forward` runs a -> b, `backward` b -> a.
struct EdgeTriangles {
  int count = 0;  ///< alive triangles that contain both a and b
  int forward = -1, backward = -1;
  /// Two triangles, one each way: an interior edge of a closed oriented manifold.
  bool manifold() const { return count == 2 && forward >= 0 && backward >= 0; }
};

/// Index triangles with per-vertex incidence lists, editable. Triangle slots are never reused:
/// a removed triangle stays dead, so indices held by a caller stay meaningful.
class MeshConnectivity {
 public:
  MeshConnectivity() = default;
  MeshConnectivity(int vertex_count, std::span<const std::array<int, 3>> triangles);
  explicit MeshConnectivity(const SurfaceMesh& mesh);

  int vertex_count() const { return static_cast<int>(incident_.size()); }
  int triangle_slots() const { return static_cast<int>(triangles_.size()); }
  bool alive(int t) const { return alive_[t] != 0; }
  const std::array<int, 3>& triangle(int t) const { return triangles_[t]; }
  /// Alive triangles at v, in the order they became incident.
  const std::vector<int>& triangles_at(int v) const { return incident_[v]; }

  EdgeTriangles edge(int a, int b) const;
  bool contains(int t, int v) const;
  /// Whether triangle t runs a -> b.
  bool runs(int t, int a, int b) const;
  /// The vertex of t that is neither a nor b.
  int opposite(int t, int a, int b) const;
  /// The vertices that share a triangle with v, ascending.
  std::vector<int> one_ring(int v) const;
  /// The triangles at v grouped into fans (joined across edges at v). Fans are ordered by their
  /// first triangle in triangles_at(v), and so are the triangles within a fan.
  std::vector<std::vector<int>> fans(int v) const;

  // Edits. While a patch is open they are journalled, and rollback_patch() undoes them all.
  int add_vertex();
  int add_triangle(const std::array<int, 3>& v);
  void remove_triangle(int t);
  /// Changes the corners of alive triangle t (incidence lists follow).
  void set_triangle(int t, const std::array<int, 3>& v);
  void begin_patch();
  void commit_patch();
  void rollback_patch();
  bool patch_open() const { return journal_open_; }

 private:
  void link(int t);
  void unlink(int t);
  struct Edit {
    enum Kind : char { kAddVertex, kAddTriangle, kRemoveTriangle, kSetTriangle } kind;
    int t;
    std::array<int, 3> old;
  };
  std::vector<std::array<int, 3>> triangles_;
  std::vector<char> alive_;
  std::vector<std::vector<int>> incident_;
  std::vector<Edit> journal_;
  bool journal_open_ = false;
};

/// A half-edge of an open boundary: `from` -> `to` is an edge of `triangle` with no triangle
/// running `to` -> `from`.
struct BoundaryHalfEdge {
  int from, to, triangle;
};

/// The boundary half-edges of the triangles `candidates` (in their order, each triangle's
/// edges in corner order), where a half-edge is open when no triangle of `against` runs the
/// other way. `tris` holds the corners of every triangle index used.
std::vector<BoundaryHalfEdge> boundary_half_edges(std::span<const Triangle> tris, std::span<const int> candidates,
                                                  std::span<const int> against);
/// The closed loops of S's open boundary, each as its vertices in the order the boundary runs
/// (a -> b along the mesh), loops ordered by their smallest start vertex; open chains and
/// loops of fewer than 3 vertices are left out.
std::vector<std::vector<int>> boundary_loops(const SurfaceMesh& mesh);

/// Per vertex, a label shared by exactly the vertices of its edge-connected component (the
/// smallest vertex index of the component).
std::vector<int> vertex_components(const SurfaceMesh& mesh);

/// Per alive triangle of `conn`, a label shared by exactly the triangles of its component,
/// triangles joined across shared edges; labels number components by their first triangle
/// (0, 1, ...); dead triangles get -1.
std::vector<int> triangle_components(const MeshConnectivity& conn);

/// Counts of manifold defects among the triangles that touch the vertices checked.
struct ManifoldDefects {
  int degenerate_triangles = 0;  ///< zero area or non-finite positions
  int boundary_edges = 0;        ///< undirected edges with one incident triangle
  int nonmanifold_edges = 0;     ///< undirected edges with more than two incident triangles
  int misoriented_edges = 0;     ///< two-triangle edges traversed the same way by both
  int nonmanifold_vertices = 0;  ///< vertices whose incident triangles form more than one fan
  bool any() const {
    return degenerate_triangles || boundary_edges || nonmanifold_edges || misoriented_edges || nonmanifold_vertices;
  }
  /// "" when none; otherwise the first kind found, as "a boundary edge" and so on.
  std::string first() const;
};

/// Checks every edge and fan at the `vertices` given (each once), and every triangle at them
/// for degeneracy. Exact for those vertices: all of their triangles are in `conn`.
ManifoldDefects validate_around(const MeshConnectivity& conn, std::span<const Vec3> positions,
                                std::span<const int> vertices);

}  // namespace meniscus::tracker
