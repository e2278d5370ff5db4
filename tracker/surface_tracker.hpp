// The tracker's step and frame driver (paper Alg. 1): the explicit surface S advected by RK3
// and the regional level sets advected on the SRG; the topology pass of S (§5, §6.1 type-1:
// voxelize, estimate, cell test, remesh) every topology period; then the §7 events it has so
// far: mesh quality operations and RLS region rearrangement.
#pragma once

#include <map>
#include <optional>
#include <span>
#include <vector>

#include "tracker/advect_rls.hpp"
#include "tracker/mesh_quality.hpp"
#include "tracker/mesh_to_rls.hpp"
#include "tracker/particles.hpp"
#include "tracker/regional_level_set.hpp"
#include "tracker/surface_mesh.hpp"
#include "tracker/topology_pass.hpp"
#include "tracker/velocity_field.hpp"
#include "tracker/volume_ledger.hpp"

namespace meniscus {
class BinaryWriter;
class BinaryReader;
}  // namespace meniscus

namespace meniscus::tracker {
struct RegionMesh;

/// What one frame hands to renderers and exporters: one closed mesh per material present,
/// S with the contoured RLS regions (S+) appended.
struct FrameSurfaces {
  std::vector<MaterialMesh> materials;  ///< ascending material id
  /// Per material: its vertices from this index on were contoured from RLS regions (S+), and so
  /// lie on the edges of the RLS lattice (origin rls_origin, spacing rls_h); exports offset them
  /// along those edges (paper §8).
  std::vector<int> rls_first_vertex;
  Vec3 rls_origin = Vec3::Zero();
  double rls_h = 0.0;  ///< 0: no RLS
  std::vector<Particle> particles;  ///< §7: liquid below the resolution, as spheres
  /// The materials' meshes as one SurfaceMesh, to validate the frame as a whole.
  SurfaceMesh as_mesh() const;
};

struct TrackerOptions {
  /// Finest grid spacing (the RLS level); S is tested and remeshed on the 2h mesh level. The
  /// quality and debris lengths are relative to it (the tracker sets quality.h from it).
  double h = 1.0;
  AdvectRlsOptions rls_advection;
  bool rls_redistance = true;  ///< restore d to a distance once per frame
  bool mesh_quality = true;    ///< run the §7 edge operations on S once per frame
  MeshQualityOptions quality;  ///< quality.h is ignored: the tracker's h is used
  bool topology = true;        ///< run topology passes on S (§5, §6.1)
  /// Topology period: 0 runs one pass per frame (resolve_topology), N > 0 one pass every N
  /// substeps inside advance(). §6.1 allows slight intersections in between.
  int topology_every_substeps = 0;
  TopologyOptions topology_options;
  bool check = false;          ///< validate S after every topology pass; stop at the first defect
  /// Book the flux of the sampled velocity through each material's mesh per substep (a
  /// diagnostic of the velocity's divergence as the vertices see it; costs about half an
  /// advection).
  bool sample_flux = false;
  /// §7: debris becomes particles, and how they move.
  ParticleOptions particles;
  /// The liquid of ruptured sheets (TopologyOptions::rupture_thickness) becomes droplets (with
  /// particles enabled). Off, it leaves the mesh, and in fluid scenes the volume control gives
  /// it back to the rest of the liquid, as a film's liquid retracts into its rim.
  bool rupture_droplets = true;
  /// After every topology pass, each liquid's free surface gives back what the pass took from
  /// its mesh (less what became droplets), or gives up what it gained, by at most h/2
  /// (tracker/volume_restoration); gains are kept when RLS regions were contoured into S.
  bool restore_volume = false;
  /// With restore_volume: each liquid's target is what it held at the start (mesh and
  /// particles) less what its particles hold now, after every pass and every advection
  /// substep, so that the drift of the sampled velocity's divergence is taken back at once too,
  /// not only the pass's change. Without RLS regions only (with them, the pass's change).
  bool restore_drift = false;
  /// §3.2, §7: mesh/RLS interconversion, once per frame after the quality pass.
  InterconversionOptions interconversion;
  /// §6.2 wrapping mode: a region that meets S keeps a film of the liquid that wraps it (the
  /// liquid with most contact) instead of being contoured into S; after `wrap_lifetime` seconds
  /// coupled to S (0: never) its wrapping is switched off and it ruptures at the next pass.
  bool wrapping = false;
  double wrap_lifetime = 0.0;
  /// Where an RLS is made when the first block converts and the tracker has none.
  Aabb rls_domain;
  RlsBandOptions rls_band;
};

class SurfaceTracker {
 public:
  /// `rls` may be empty (no RLS regions) or hold initialised regions.
  SurfaceTracker(SurfaceMesh initial, std::optional<RegionalLevelSet> rls = std::nullopt,
                 TrackerOptions options = {});

  /// Moves the surface by the velocity u from time t to t + dt (§4).
  void advance(const VelocityField& u, double t, double dt);
  /// The per-frame topology pass (with topology_every_substeps == 0; otherwise the passes already ran
  /// in advance()). `u` at time t back-traces node materials over the period (may be null).
  /// Returns the statistics of the passes since the previous call, summed.
  TopologyStats resolve_topology(const VelocityField* u = nullptr, double t = 0.0);
  /// Per-frame events of §7 that run after the topology pass: mesh quality operations, debris
  /// to particles (with u's velocity at time t, when given), particles back into their liquid,
  /// RLS redistancing and region rearrangement.
  void improve_and_convert(const VelocityField* u = nullptr, double t = 0.0);
  FrameSurfaces extract() const;

  /// Each liquid's volume as the frame's exports hold it: S, plus its regions (S+), less the
  /// regions it surrounds alone (their cavities), plus its particles. Contours the regions, so
  /// it costs them.
  std::map<MaterialId, double> liquid_volumes() const;
  /// Fastest speed of u over mesh vertices and RLS interface nodes at time t (for CFL).
  double max_speed(const VelocityField& u, double t) const;
  const SurfaceMesh& mesh() const { return mesh_; }
  const std::optional<RegionalLevelSet>& rls() const { return rls_; }
  /// What the last quality pass did.
  const MeshQualityStats& last_quality() const { return last_quality_; }
  int topology_passes() const { return passes_; }
  const std::vector<Particle>& particles() const { return particles_; }
  /// A closed body of liquid joins S, or the RLS as a region in the air (a scene's later body).
  /// Its volume is booked to no stage.
  void add_liquid(const SurfaceMesh& body, bool as_region = false);
  /// Adds particles (scenes that seed them, tests).
  void add_particles(const std::vector<Particle>& p) { particles_.insert(particles_.end(), p.begin(), p.end()); }
  /// The containers particles bounce off (ParticleOptions::solid_distance, solid_normal).
  void set_particle_solids(std::function<double(const Vec3&)> distance, std::function<Vec3(const Vec3&)> normal) {
    options_.particles.solid_distance = std::move(distance);
    options_.particles.solid_normal = std::move(normal);
  }
  /// What interconversion did since the last call.
  ConversionStats take_conversion_stats() { return std::exchange(conversions_, {}); }
  /// What happened to particles since the last call.
  ParticleStats take_particle_stats() { return std::exchange(particle_stats_, {}); }
  /// Each material's mesh volume change since the last call, by stage (S only: RLS regions
  /// are not in it).
  std::map<MaterialId, StageVolumes> take_volume_changes() { return ledger_.take(); }

  /// The state a later run needs to go on exactly from here, between frames (after
  /// improve_and_convert): S, the RLS, the last pass's memory and the counters
  /// (tracker/tracker_state.cpp; pipeline/checkpoint). The options are the scene's, not state.
  void save_state(BinaryWriter& out) const;
  /// Replaces this tracker's state by a saved one; throws std::runtime_error if it is malformed.
  void load_state(BinaryReader& in);

 private:
  SurfaceMesh mesh_;
  std::optional<RegionalLevelSet> rls_;
  TrackerOptions options_;
  MeshQualityStats last_quality_;
  void topology_pass(const VelocityField* u, double t);
  bool restores_drift() const;
  /// restore_drift: each liquid's mesh volume target (reference_ less its particles).
  std::map<MaterialId, double> drift_targets() const;
  /// The material around x as the last topology pass's field has it at the nearest node (air
  /// where no pass has run or no liquid is).
  MaterialId pass_material_at(const Vec3& x) const;
  /// What fills the ether at x for L_R and the wrapping material (Eq. 5, §6.2): solid inside the
  /// containers (set_particle_solids), else pass_material_at.
  MaterialId ether_at(const Vec3& x) const;
  void regions_to_particles(const VelocityField* u, double t);
  /// §6.1 S+: moves the S+ the last pass put into S (materials from kRegionSurface on) to
  /// region_surfaces_: after the quality pass kept it coincident with the cavities around it,
  /// and before anything else changes S (a step, the next pass).
  void take_region_surfaces();
  /// The attached regions' S+ from the last pass, by code, labelled with their liquids: in S
  /// still, or taken out.
  std::map<int, MaterialMesh> region_surfaces() const;
  void share_torn_surfaces(const std::vector<int>& torn, int first);
  void update_regions(const VelocityField* u, double t);
  void blocks_to_regions();
  void choose_wrapping(std::span<const RegionMesh> contours);
  struct FilmCap {
    int code;
    MaterialId liquid;
    std::vector<Vec3> positions;
  };
  std::vector<FilmCap> rupturing_films() const;
  void film_droplets(const std::vector<FilmCap>& caps, const VelocityField* u, double t);
  TopologyMemory memory_;
  VolumeLedger ledger_;
  TopologyStats pending_;  // summed over the passes since resolve_topology() last returned
  double period_ = 0.0;    // time since the last pass
  int substeps_ = 0, passes_ = 0;
  std::vector<Particle> particles_;
  std::map<int, MaterialMesh> region_surfaces_;  // taken S+ (take_region_surfaces)
  bool surfaces_in_s_ = false;                   // S holds the last pass's S+
  std::map<MaterialId, double> reference_;  // restore_drift: each liquid's volume at the start
  ParticleStats particle_stats_;
  ConversionStats conversions_;
};

}  // namespace meniscus::tracker
