// Mesh -> RLS (paper §3.2, §7): small, smooth liquid blocks trapped inside one other liquid
// (an oil drop in water) and small pockets of air in a liquid (a bubble) leave S and become RLS
// regions, so that S keeps only what meshes do well. A block is a closed component of S whose
// every vertex has its contact twin in one cavity component of the liquid around it; a pocket
// is a cavity with no twins at all. Both convert when |V(S_I)| (Eq. 1) is small and the feature
// size F(S_I) (Eq. 2) large.
#pragma once

#include <vector>

#include "tracker/regional_level_set.hpp"
#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

/// The thresholds of mesh/RLS interconversion, in units of the tracker's h.
struct InterconversionOptions {
  bool enabled = false;
  double max_volume = 1000.0;  ///< mesh -> RLS below |V| = max_volume h^3 (the paper's (10h)^3)
  /// ... and above F(S_I) = min_feature h (the paper's 4h); an attached region (S+) becomes
  /// mesh only when its F is at least this too
  double min_feature = 4.0;
  /// RLS -> mesh (§7 condition 1) once a region's isosurface area passes max_area h^2: twice
  /// the area of a sphere of max_volume, so that a converted block does not turn straight back.
  double max_area = 970.0;
  /// RLS -> mesh (§7 condition 2) when the region's wrapping material is a gas or a solid.
  bool wrapped_by_gas_to_mesh = true;
  /// RLS -> mesh when a region comes within near h of S: type-1 remeshing then merges it on the
  /// contact cells only, where the 2h type-2 contouring of the coupling would redo all of it
  /// (about -6% of a drop of radius 4h). A block converts to RLS only farther than 1.5 near
  /// from the rest of S, so a drop does not turn back and forth. 0: off, the default: in
  /// scenes/oil_droplets.json the mesh merge at the surface lost more (oil at least 90.7% of
  /// its volume, against 94.3% with the region contoured in by the coupling).
  double near = 0.0;
};

/// What interconversion did (stats.jsonl's "interconversion").
struct ConversionStats {
  int to_rls = 0;   ///< blocks and pockets of S that became regions
  int to_mesh = 0;  ///< regions that became mesh
};

struct LiquidBlock {
  MaterialId around = kAir;  ///< the liquid it is trapped in
  double volume = 0.0;       ///< |V(S_I)|
  double feature = 0.0;      ///< F(S_I), Eq. 2
  /// Its outward closed boundary, labelled with the block's material (air for a pocket).
  MaterialMesh mesh;
  std::vector<int> components;  ///< the vertex_components labels of S it covers (block, cavity)
};

/// F(S_I) of Eq. 2 for a closed outward mesh: the (1 - w)-weighted mean of 2 D(X_i) over its
/// vertices, w the quartic spline of D / 3h. D, the distance to the medial axis, is estimated as
/// half the distance along the inward normal to the opposite side. 0 when every D is tiny.
double feature_size(const MaterialMesh& block, double h);

/// The blocks and pockets of S that §3.2 hands to the RLS.
std::vector<LiquidBlock> find_rls_blocks(const SurfaceMesh& mesh, double h, const InterconversionOptions& options);

/// How far out to move the region made from `block` (RegionalLevelSet::add_mesh_region) so
/// that its contour encloses the block's volume: contouring at h cuts chords through a curved
/// surface, about 2.5% of a drop of radius 5h. Found by Newton steps on a small RLS of the
/// block alone, on the lattice of `like`.
double volume_matching_offset(const RegionalLevelSet& like, const MaterialMesh& block);

/// Removes the blocks' components (block and cavity copies) from S.
void remove_blocks(SurfaceMesh& mesh, const std::vector<LiquidBlock>& blocks);

}  // namespace meniscus::tracker
