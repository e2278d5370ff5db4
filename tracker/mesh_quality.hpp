// Mesh quality improvement of S (paper §7, as El Topo does it, Brochu & Bridson 2009): edge
// split of long edges, edge collapse of short ones, Delaunay edge flips, tangential smoothing,
// and singular-vertex pinch, on the closed per-material meshes of S. Each material's mesh has
// its own vertices, so no operation can join two materials. The two coincident copies of a
// liquid-liquid contact interface stay consistent: vertices at the same position in two
// materials are twins, and every operation on one copy is applied to the other as well, or to
// neither.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

struct MeshQualityOptions {
  double h = 1.0;               ///< grid spacing the lengths below are relative to
  double min_edge = 0.5;        ///< collapse edges shorter than min_edge * h
  double max_edge = 1.5;        ///< split edges longer than max_edge * h
  double feature_angle = 40.0;  ///< degrees; sharper dihedral angles are features: no flip across,
                                ///< no collapse that moves a feature vertex
  double max_volume_change = 0.02;  ///< per operation, in h^3
  double smoothing = 0.5;       ///< tangential smoothing weight per pass (0: off)
  int passes = 3;               ///< rounds of split, collapse, flip, smooth
  bool split = true, collapse = true, flip = true;
  /// Collapses and flips run tile by tile, in parallel, with the same outcome on any thread
  /// count (tracker/quality_tiles); false: one sweep over the candidates in order (the
  /// benchmarks' baseline).
  bool tiles = true;
  /// Called with the whole mesh after every operation (and smoothing sweep): for tests and
  /// --check style validation; slow.
  std::function<void(const SurfaceMesh&)> after_operation;
};

struct MeshQualityStats {
  int splits = 0, collapses = 0, flips = 0, smoothed = 0, pinches = 0;
  int debris = 0;             ///< components below the resolution removed
  int rejected = 0;           ///< candidate operations refused by a check
  double volume_change = 0;   ///< sum over operations of |dV| (signed-volume change), in volume units
  MeshQualityStats& operator+=(const MeshQualityStats& o);
  /// The operation counts as key/value pairs, in the order of stats.jsonl's "quality" object.
  std::vector<std::pair<std::string, double>> fields() const;
};

/// Improves S in place. After it, every material's mesh is still closed, manifold and oriented
/// if it was before; twins still coincide.
MeshQualityStats improve_mesh_quality(SurfaceMesh& mesh, const MeshQualityOptions& options);
/// The same, leaving `mesh` as it was: returns the improved mesh and its statistics in `stats`.
SurfaceMesh improved_mesh_quality(const SurfaceMesh& mesh, const MeshQualityOptions& options, MeshQualityStats& stats);

/// Splits vertices whose incident triangles form several fans (a singular vertex, where two
/// sheets of one material touch at a point) into one vertex per fan. Returns how many were added.
int pinch_singular_vertices(SurfaceMesh& mesh);

/// A closed piece that debris removal took out of S.
struct RemovedPiece {
  MaterialId material = kAir;
  double volume = 0.0;  ///< Eq. 1; negative for a piece turned inside out
  Vec3 centroid = Vec3::Zero();  ///< of its vertices
};

/// Removes connected components that fit in a box of edge `size` in every direction, or that
/// enclose less than size^3 either way (a sheet squeezed flat, whose volume round-off may turn
/// negative): debris below the grid's resolution that remeshing, pinching and converging flows
/// can leave (§7 would make particles of them; those are not built yet), and components of
/// negative volume that no positive component of their material encloses (bodies crushed
/// inside out). Inner shells (bubbles) stay. Returns how many components went.
/// With `pieces`, what went is appended to it (the tracker makes particles of it), and so are
/// the components of positive volume below `convert_below` (§7's tiny pieces, for particles).
int remove_debris(SurfaceMesh& mesh, double size, std::vector<RemovedPiece>* pieces = nullptr,
                  double convert_below = 0.0);

}  // namespace meniscus::tracker
