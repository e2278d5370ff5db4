// The explicit surface S of paper §3.1: vertex positions, triangles, and a material id on each
// vertex and triangle. Every material's subset is a closed manifold oriented outward, so where
// two liquids touch, each keeps its own copy of the contact interface (§6.1).
#pragma once

#include <array>
#include <functional>
#include <span>
#include <utility>
#include <vector>

#include "base/vec.hpp"

namespace meniscus::tracker {

/// Material ids as in paper §3.3: 0 solid, 1 air, 2.. liquids.
using MaterialId = int;
constexpr MaterialId kSolid = 0;
constexpr MaterialId kAir = 1;
constexpr MaterialId kFirstLiquid = 2;
/// Scenes name liquids below kRegionSurface. From it on, an id names the S+ of an RLS region
/// (§6.1) in S, from the topology pass that contours it until the tracker takes it out: the
/// region stays in the RLS in contact with S, and this is its surface, coincident with the
/// cavity the pass gave the liquids around it. Below 64: remeshing keys its stencil points by
/// edge * 64 + material.
constexpr MaterialId kRegionSurface = 32;
constexpr int kMaxRegionSurfaces = 32;
inline bool is_region_surface(MaterialId m) { return m >= kRegionSurface; }
static_assert(kRegionSurface + kMaxRegionSurfaces <= 64);

struct Triangle {
  std::array<int, 3> v;  ///< vertex indices, counter-clockwise seen from outside the material
  MaterialId material;
};

/// A per-material piece of S with compact indices, for export and rendering.
struct MaterialMesh {
  MaterialId material = kAir;
  std::vector<Vec3> positions;
  std::vector<std::array<int, 3>> triangles;
};

/// Positions and triangles of a surface owned elsewhere (S as a topology pass left it).
struct SurfaceView {
  std::span<const Vec3> positions;
  std::span<const Triangle> triangles;
};

class SurfaceMesh {
 public:
  int add_vertex(const Vec3& p, MaterialId m);
  /// Adds a triangle; all three vertices must carry material m.
  int add_triangle(int a, int b, int c, MaterialId m);
  /// Appends another mesh; with `reversed`, its triangles flip orientation and, if
  /// `as_material` >= 0, vertices and triangles are relabelled to that material.
  void append(const SurfaceMesh& other, bool reversed = false, MaterialId as_material = -1);
  /// Appends a compact per-material mesh with its material label.
  void append(const MaterialMesh& m);
  /// Removes every vertex and triangle of material m.
  void remove_material(MaterialId m);
  /// Removes the triangles `drop` picks, then the vertices no triangle uses.
  void remove_triangles(const std::function<bool(const Triangle&)>& drop);
  /// Splices a patch into S in time proportional to the patch: the triangles in the slots
  /// `removed` (ascending, distinct) go, `added` take those slots in order and then are
  /// appended; if fewer are added, the last triangles move into the slots left over, highest
  /// slot first. Returns the moves (from slot, to slot) in the order they were made (a triangle
  /// may move twice). Vertices are kept (remove_unused_vertices drops them).
  std::vector<std::pair<int, int>> replace_triangles(std::span<const int> removed, std::span<const Triangle> added);
  /// Room for this many vertices and triangles without reallocation.
  void reserve(int vertices, int triangles);
  /// Removes the vertices no triangle uses (renumbering the others in order).
  void remove_unused_vertices();

  int vertex_count() const { return static_cast<int>(positions_.size()); }
  int triangle_count() const { return static_cast<int>(triangles_.size()); }
  const std::vector<Vec3>& positions() const { return positions_; }
  /// Vertex positions may move freely (advection); connectivity may not change through this.
  std::span<Vec3> mutable_positions() { return positions_; }
  const std::vector<MaterialId>& vertex_materials() const { return vertex_materials_; }
  const std::vector<Triangle>& triangles() const { return triangles_; }
  SurfaceView view() const { return {positions_, triangles_}; }
  /// Exchanges the positions with `p`, which must have one per vertex: advection writes the new
  /// positions into a buffer and swaps, so that the old ones can be kept without a copy.
  void swap_positions(std::vector<Vec3>& p);
  /// Gives up the positions and triangles (the mesh is left empty).
  std::pair<std::vector<Vec3>, std::vector<Triangle>> release() &&;

  /// Materials that own at least one triangle, ascending.
  std::vector<MaterialId> materials() const;
  /// The compact closed mesh of material m (empty if m has no triangles).
  MaterialMesh material_mesh(MaterialId m) const;
  Aabb bounds() const;

 private:
  std::vector<Vec3> positions_;
  std::vector<MaterialId> vertex_materials_;
  std::vector<Triangle> triangles_;
};

/// Signed enclosed volume of a set of triangles (paper Eq. 1).
double enclosed_volume(std::span<const Vec3> positions, std::span<const std::array<int, 3>> tris);
/// Total area of a set of triangles.
double surface_area(std::span<const Vec3> positions, std::span<const std::array<int, 3>> tris);
/// The corner indices of every triangle of S, in order (for TriangleGrid, enclosed_volume).
std::vector<std::array<int, 3>> triangle_corners(const SurfaceMesh& mesh);

}  // namespace meniscus::tracker
