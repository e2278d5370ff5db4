// Topological and geometric checks of S (DESIGN.md "mesh invariants"): each material's subset
// closed, edge- and vertex-manifold, consistently oriented, with its enclosed volume (Eq. 1).
#pragma once

#include <string>
#include <vector>

#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

struct MaterialReport {
  MaterialId material = kAir;
  int triangles = 0;
  int boundary_edges = 0;       ///< undirected edges with one incident triangle
  int nonmanifold_edges = 0;    ///< undirected edges with more than two incident triangles
  int misoriented_edges = 0;    ///< two-triangle edges traversed the same way by both
  int nonmanifold_vertices = 0; ///< vertices whose incident triangles form more than one fan
  int degenerate_triangles = 0; ///< zero area or non-finite positions
  double volume = 0.0;          ///< Eq. 1 over the whole material
  std::vector<double> component_volumes;  ///< per edge-connected component, in first-triangle order

  bool closed_manifold() const {
    return boundary_edges == 0 && nonmanifold_edges == 0 && misoriented_edges == 0 &&
           nonmanifold_vertices == 0 && degenerate_triangles == 0;
  }
};

struct MeshReport {
  std::vector<MaterialReport> materials;  ///< ascending material id
  int mixed_triangles = 0;  ///< triangles whose vertices carry another material

  bool ok() const;
  /// "" when ok(); otherwise one sentence naming the first defect found.
  std::string first_defect() const;
  const MaterialReport* find(MaterialId m) const;
};

MeshReport validate(const SurfaceMesh& mesh);

}  // namespace meniscus::tracker
