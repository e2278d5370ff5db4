// The editable state of the mesh quality pass (paper §7): S's geometry and materials beside its
// connectivity (tracker/mesh_connectivity) and contact twins, with the geometric predicates
// every edge operation shares. Internal to the quality operations (edge_split, edge_collapse,
// edge_flip, smooth_vertices); the public entry points are in tracker/mesh_quality.hpp.
#pragma once

#include <functional>
#include <span>
#include <utility>
#include <vector>

#include "tracker/contact_twins.hpp"
#include "tracker/mesh_connectivity.hpp"
#include "tracker/mesh_quality.hpp"

namespace meniscus::tracker {

struct QualityMesh {
  std::vector<Vec3> pos;
  std::vector<MaterialId> vmat;
  std::vector<MaterialId> tmat;
  std::vector<char> vert_dead;
  MeshConnectivity conn;
  ContactTwins twins;
  MeshQualityOptions o;
  double cos_feature = 0;
  MeshQualityStats stats;

  QualityMesh(const SurfaceMesh& m, const MeshQualityOptions& options);

  Vec3 normal(int t) const;  ///< twice the area, outward
  static double volume_of(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)) / 6.0; }
  double volume(int t) const;
  double total_volume() const;
  double h3() const { return o.h * o.h * o.h; }
  bool feature_edge(int a, int b) const;  ///< dihedral angle sharper than the feature angle, or not manifold
  bool feature_vertex(int v) const;
  /// Whether moving v by d would turn one of its triangles over (or flat).
  bool folds_if_moved(int v, const Vec3& d) const;
  int add_vertex(const Vec3& p, MaterialId m);
  int add_triangle(const std::array<int, 3>& v, MaterialId m);
  /// Undirected edges (a < b) of the alive triangles, in triangle order.
  std::vector<std::pair<int, int>> edges() const;
  double length(const std::pair<int, int>& e) const { return (pos[e.first] - pos[e.second]).norm(); }
  /// Changes the volume of the material of `verts` by `amount`, shared among those of them that
  /// may move (not on a feature, not locked; a twin moves with its partner), each along its
  /// volume gradient, where the change is exact: how a flip gives back what it cut off. A move
  /// that would fold a triangle, or be longer than h/100 (a nearly flat ring, whose move would
  /// shape the surface rather than mend it: larger moves tore Enright's sheet at 64^3), is
  /// left out.
  void give_volume(std::span<const int> verts, double amount);
  /// Reports the mesh to options.after_operation, if set.
  void checkpoint() const;
  SurfaceMesh result() const;
};

/// Whether edge {a, b} is worth an operation (refusals counted into `stats`); reads only the
/// one-rings of a and b.
using EdgeTest = std::function<bool(int a, int b, MeshQualityStats& stats)>;
/// One operation on edge {a, b}, counting into `stats`; reads and changes only the vertices
/// within two edges of a, b and their twins.
using EdgeOperation = std::function<void(int a, int b, MeshQualityStats& stats)>;
/// Runs `op` on the `edges` that pass `wanted` when their turn comes (in their order within
/// each tile), the tiles of one colour in parallel where no two can meet, what no tile could
/// hold alone afterwards (tracker/quality_tiles.cpp): the outcome is the same with any thread
/// count.
void sweep_edges_in_tiles(QualityMesh& q, std::span<const std::pair<int, int>> edges, const EdgeTest& wanted,
                          const EdgeOperation& op);

// One pass of each operation over the whole mesh (each in its own file).
void split_pass(QualityMesh& q);
void collapse_pass(QualityMesh& q);
void flip_pass(QualityMesh& q);
void smooth_pass(QualityMesh& q);

}  // namespace meniscus::tracker
