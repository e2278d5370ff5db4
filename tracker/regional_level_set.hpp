// The regional level set field of paper §3.3: on every node of the SRG a pair (r, d) of region
// code and distance to the nearest RLS interface, with the region table M_R(k) (material of
// region k) and L_R(k) (materials of non-RLS fluids next to region k, Eq. 5). Code 0 is the
// "ether": everything that is not inside an RLS region.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "tracker/rls_value.hpp"
#include "tracker/srg.hpp"
#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

struct RegionInfo {
  MaterialId material = kAir;          ///< M_R(k)
  std::vector<MaterialId> adjacent;    ///< L_R(k), ascending
  /// §6.2 wrapping mode: the liquid whose film wraps the region when it meets S (kAir: none,
  /// the coupling contours the region into S and it ruptures).
  MaterialId wrapping = kAir;
  double wrapped_time = 0.0;  ///< scene time the region has spent coupled to S while wrapped
  MaterialId film = kAir;     ///< the last liquid that wrapped it (its droplets' when it ruptures)
  /// §6.1 S+: the region met S and stays in the RLS (TopologyOptions::keep_regions); the
  /// liquids of S around it hold its cavity, so exports add its surface and carve nothing.
  bool attached = false;
};

/// A region given by a signed distance function: negative inside, |value| ~ distance.
struct ImplicitRegion {
  int code;
  std::function<double(const Vec3&)> sdf;
};

/// A region given by a closed, outward-oriented mesh.
struct MeshRegion {
  int code;
  MaterialMesh mesh;
};

struct RlsBandOptions {
  double band = 3.0;  ///< half-width of the h-level band around RLS interfaces, in units of h
};

class RegionalLevelSet {
 public:
  using LevelValues = std::array<std::vector<RlsValue>, Srg::kLevels>;

  RegionalLevelSet() = default;
  RegionalLevelSet(const Aabb& domain, double h, RlsBandOptions options = {});

  /// Adds a region of material m; returns its code (1, 2, ...).
  int add_region(MaterialId m);
  int region_count() const { return static_cast<int>(regions_.size()); }  ///< including ether 0
  const RegionInfo& region(int code) const { return regions_.at(code); }
  RegionInfo& region(int code) { return regions_.at(code); }
  const std::vector<RegionInfo>& regions() const { return regions_; }

  /// Sets every node from implicit regions (a later region carves earlier ones): the code of
  /// the last region whose sdf is negative, d = the smallest |sdf|. Refines the band first.
  void initialize(const std::vector<ImplicitRegion>& shapes);
  /// Sets every node from closed meshes (applied after `shapes`, so they carve them): inside
  /// by voxelization (§5.1), d the exact distance to the nearest mesh within the band.
  void initialize(const std::vector<ImplicitRegion>& shapes, const std::vector<MeshRegion>& meshes);

  /// Adds a region of material m inside the closed outward `mesh` (mesh -> RLS, §7): the grid
  /// is refined around it, its nodes take the new code and d the distance to the mesh (the
  /// paper initialises d_R from d_S). `offset` moves the region's interface that far outward
  /// from the mesh (inward when negative), less than the band. Returns the code.
  int add_mesh_region(MaterialId m, const MaterialMesh& mesh, double offset = 0.0);

  const Srg& grid() const { return grid_; }
  const LevelValues& values() const { return values_; }
  /// Replaces grid and values together (advection builds both for G_new).
  void assign(Srg grid, LevelValues values);
  const RlsBandOptions& options() const { return options_; }

  /// phi at x: trilinear weights combined by Eq. 12-15.
  RlsValue sample(const Vec3& x) const;
  static RlsValue sample(const Srg& grid, const LevelValues& values, const Vec3& x);

  /// Background-cell refinement for the band of half-width band_h (in h) around the
  /// interfaces of `values` on `grid` once they have moved up to `travel` (scene units):
  /// level 2 in the band, level 1 one cell further out.
  static std::vector<std::uint8_t> band_levels(const Srg& grid, const LevelValues& values,
                                               double band_h, double travel);

  /// Background cells in that band, and their dilation into levels.
  static std::vector<std::uint8_t> band_seed(const Srg& grid, const LevelValues& values, double band_h,
                                             double travel);
  static std::vector<std::uint8_t> dilate(const Srg& grid, const std::vector<std::uint8_t>& seed, int margin);

  /// Regions end at the lattice's walls: its outermost nodes are ether, at distance 0 where
  /// they were in a region (rls_walls.cpp). Every change of the field (initialize, assign)
  /// applies it, so each region's contour is closed.
  static void close_at_walls(const Srg& grid, LevelValues& values);

  /// Copies each finer node's value onto the coincident coarser nodes, so that every level
  /// agrees where they share a point.
  static void restrict_to_coarse(const Srg& grid, LevelValues& values);

  /// Recomputes L_R(k) of Eq. 5 for every region: the materials of ether (code 0) nodes that
  /// are grid neighbours of region k's nodes. `ether_material(level, node)` says what fills
  /// the ether there (the voxelized mesh material; air where no mesh is).
  void update_adjacent_materials(const std::function<MaterialId(int, int)>& ether_material);

  /// Bytes of grid tables and values.
  size_t memory_bytes() const;

 private:
  Srg grid_;
  LevelValues values_;
  std::vector<RegionInfo> regions_;
  RlsBandOptions options_;
};

}  // namespace meniscus::tracker
