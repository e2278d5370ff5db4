// Tracker driver: advection of S and of the RLS per substep, per-frame events, extraction.
#include "tracker/surface_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "tracker/advect_mesh.hpp"
#include "base/union_find.hpp"
#include "base/check.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/mesh_quality.hpp"
#include "tracker/redistance_rls.hpp"
#include "tracker/volume_restoration.hpp"
#include "tracker/region_coupling.hpp"
#include "tracker/region_rearrange.hpp"
#include "tracker/rls_contour.hpp"
#include "tracker/rls_to_mesh.hpp"
#include "tracker/triangle_grid.hpp"
#include "tracker/voxelize.hpp"
#include "tracker/volume_ledger.hpp"

namespace meniscus::tracker {

SurfaceTracker::SurfaceTracker(SurfaceMesh initial, std::optional<RegionalLevelSet> rls, TrackerOptions options)
    : mesh_(std::move(initial)), rls_(std::move(rls)), options_(options) {
  options_.quality.h = options_.h;
  // Passes within advance() have no quality pass after them and steps before the next frame's
  // exports, which an S+ taken out of S would not follow: there regions that meet S join it.
  if (options_.topology_every_substeps > 0) options_.topology_options.keep_regions = false;
  ledger_.reset(mesh_);
  // L_R before any pass, so the first frame's exports carve the regions too: S scanned once on
  // the RLS grid.
  if (rls_ && rls_->region_count() > 1 && mesh_.triangle_count() > 0) {
    const Voxelization vox = voxelize(mesh_, rls_->grid());
    rls_->update_adjacent_materials([&](int level, int node) {
      const NodeState& s = vox.states[level][node];
      return s.kind == NodeState::Kind::inside ? s.material : kAir;
    });
  }
}

bool SurfaceTracker::restores_drift() const {
  return options_.restore_volume && options_.restore_drift && !(rls_ && rls_->region_count() > 1);
}

std::map<MaterialId, double> SurfaceTracker::drift_targets() const {
  std::map<MaterialId, double> target;
  for (MaterialId m : mesh_.materials()) {
    if (reference_.count(m)) target[m] = reference_.at(m);
  }
  for (const Particle& p : particles_) {
    if (target.count(p.material)) target[p.material] -= particle_volume(p);
  }
  return target;
}

void SurfaceTracker::advance(const VelocityField& u, double t, double dt) {
  take_region_surfaces();  // S+ is the frame's output, not part of S the steps move
  if (options_.sample_flux) ledger_.record_flux(mesh_, u, t + 0.5 * dt, dt);
  if (restores_drift() && reference_.empty()) reference_ = liquid_volumes();  // S and particles: no regions
  // The first step after a pass keeps the pass's positions for the next pass's estimation.
  KeptSurface& kept = memory_.surface;
  const bool keep = options_.topology && !kept.has_positions;
  advect_mesh(mesh_, u, t, dt, keep ? &kept.positions : nullptr);
  if (!particles_.empty()) {
    advance_particles(particles_, u, t, dt, options_.particles, [this](const Vec3& x) { return pass_material_at(x); },
                      particle_stats_);
  }
  kept.has_positions = kept.has_positions || keep;
  ledger_.record(VolumeStage::advection, mesh_);
  if (restores_drift()) {
    // The sampled velocity's divergence, taken back at once (the kept positions, if any, are
    // the pass's and stay).
    restore_volumes(mesh_, drift_targets(), 0.5 * options_.h, options_.particles.solid_distance);
    ledger_.record(VolumeStage::restoration, mesh_);
  }
  if (rls_ && rls_->region_count() > 1) advect_rls(*rls_, u, t, dt, options_.rls_advection);
  period_ += dt;
  if (options_.topology && options_.topology_every_substeps > 0 && ++substeps_ % options_.topology_every_substeps == 0) {
    topology_pass(&u, t + dt);
  }
}

void SurfaceTracker::topology_pass(const VelocityField* u, double t) {
  const double period = period_;
  std::function<Vec3(const Vec3&)> back_trace;
  if (u) back_trace = [u, t, period](const Vec3& x) { return Vec3(x - period * u->at(x, t)); };
  take_region_surfaces();
  region_surfaces_.clear();  // the pass contours the attached regions anew
  const std::vector<FilmCap> caps = rupturing_films();
  std::vector<RemovedPiece> droplets;
  std::vector<char> was_attached;  // per region code, before the pass
  if (rls_) {
    for (const RegionInfo& r : rls_->regions()) was_attached.push_back(r.attached);
  }
  // What each liquid held before the pass, the target of restoring the pass's change alone.
  const bool restore = options_.restore_volume && mesh_.triangle_count() > 0;
  std::map<MaterialId, double> before;
  if (restore && !restores_drift()) before = material_volumes(mesh_);
  const TopologyStats s = tracker::resolve_topology(mesh_, options_.h, options_.topology_options, back_trace,
                                                    memory_, rls_ ? &*rls_ : nullptr, &droplets);
  surfaces_in_s_ = s.staying_regions > 0;
  for (int code : memory_.coupled_regions) {  // the film's age (§6.2)
    RegionInfo& r = rls_->region(code);
    if (r.wrapping >= kFirstLiquid) r.wrapped_time += period;
  }
  if (!caps.empty()) film_droplets(caps, u, t);
  std::erase_if(droplets, [](const RemovedPiece& d) { return is_region_surface(d.material); });  // the RLS holds it
  pending_ += s;
  ledger_.record(VolumeStage::topology, mesh_);
  const bool shed = options_.particles.enabled && options_.rupture_droplets;
  if (!droplets.empty()) {
    for (const RemovedPiece& d : droplets) ledger_.rebook(d.material, -d.volume, VolumeStage::topology, VolumeStage::rupture);
    if (shed) spawn_particles(particles_, droplets, u, t, particle_stats_);
  }
  if (restore) {
    if (restores_drift()) {
      before = drift_targets();
    } else if (shed) {
      for (const RemovedPiece& d : droplets) before[d.material] -= d.volume;
    }
    // Gains too (contouring gives a sheet's cells to its neighbours), unless RLS regions were
    // contoured into S: then S gained liquid that was not its own before.
    const std::map<MaterialId, double>& now = ledger_.last();  // S as the ledger just recorded it
    std::erase_if(before, [&](const auto& mv) {
      return !now.count(mv.first) || (s.absorbed_regions > 0 && now.at(mv.first) >= mv.second);
    });
    // A region that attached in this pass took its cavity out of the one liquid it sat in
    // (whose exports carved it before): that liquid's mesh is smaller by the region's S+.
    if (surfaces_in_s_) {
      const std::map<MaterialId, double> v = material_volumes(mesh_);
      for (size_t j = 0; j < memory_.region_surfaces.size(); ++j) {
        const int code = memory_.region_surfaces[j];
        const RegionInfo& info = rls_->region(code);
        std::vector<MaterialId> around = info.adjacent;
        std::erase(around, kSolid);
        const auto sv = v.find(kRegionSurface + static_cast<int>(j));
        if (!info.attached || was_attached[code] || sv == v.end() || around.size() != 1 ||
            around[0] == info.material || !before.count(around[0])) {
          continue;
        }
        before[around[0]] -= sv->second;
      }
    }
    // The next pass estimates from S as this one left it.
    KeptSurface& kept = memory_.surface;
    if (!kept.has_positions) kept.positions = mesh_.positions(), kept.has_positions = true;
    restore_volumes(mesh_, before, 0.5 * options_.h, options_.particles.solid_distance);
    ledger_.record(VolumeStage::restoration, mesh_);
  }
  period_ = 0.0;
  ++passes_;
  if (options_.check) {
    const MeshReport report = validate(mesh_);
    MENISCUS_CHECK(report.ok(), "--check after topology pass " + std::to_string(passes_) + ": " + report.first_defect());
  }
}

TopologyStats SurfaceTracker::resolve_topology(const VelocityField* u, double t) {
  if (options_.topology && options_.topology_every_substeps == 0 && mesh_.triangle_count() > 0) topology_pass(u, t);
  TopologyStats out = pending_;
  pending_ = {};
  return out;
}

MaterialId SurfaceTracker::pass_material_at(const Vec3& x) const {
  const Srg* grid = memory_.grid.get();
  if (!grid) return kAir;
  const Srg::Stencil st = grid->locate(x);
  const int best = static_cast<int>(std::max_element(st.weights.begin(), st.weights.end()) - st.weights.begin());
  const int code = memory_.field[st.level][st.nodes[best]].code;
  return code >= kFirstLiquid ? code : kAir;
}

MaterialId SurfaceTracker::ether_at(const Vec3& x) const {
  const auto& solid = options_.particles.solid_distance;
  return solid && solid(x) < 0 ? kSolid : pass_material_at(x);
}

void SurfaceTracker::improve_and_convert(const VelocityField* u, double t) {
  const auto medium = [this](const Vec3& x) { return pass_material_at(x); };
  // Particles that entered their own liquid since the last frame rejoin it (before this
  // frame's debris is added, so that a new particle moves for a frame first).
  if (!particles_.empty() && options_.particles.absorb) absorb_particles(particles_, medium, particle_stats_);
  if (options_.mesh_quality && mesh_.triangle_count() > 0) {
    SurfaceMesh improved = improved_mesh_quality(mesh_, options_.quality, last_quality_);
    if (options_.topology) memory_.surface.keep(std::move(mesh_));
    mesh_ = std::move(improved);
    ledger_.record(VolumeStage::quality, mesh_);
    last_quality_.pinches += pinch_singular_vertices(mesh_);
    take_region_surfaces();  // before debris removal, which would take a small S+ for debris
    std::vector<RemovedPiece> pieces;
    const ParticleOptions& po = options_.particles;
    last_quality_.debris += remove_debris(mesh_, 0.5 * options_.h, po.enabled ? &pieces : nullptr,
                                          po.enabled ? po.max_volume * std::pow(options_.h, 3) : 0.0);
    spawn_particles(particles_, pieces, u, t, particle_stats_);
    ledger_.record(VolumeStage::cleanup, mesh_);
  }
  take_region_surfaces();
  update_regions(u, t);
  // Last of the frame (after redistancing and L_R): a new region starts from the exact
  // distances to the mesh it was, and with the liquid it was trapped in as its ether.
  if (options_.interconversion.enabled && options_.topology) blocks_to_regions();
}

void SurfaceTracker::add_liquid(const SurfaceMesh& body, bool as_region) {
  if (as_region) {
    if (!rls_) rls_.emplace(options_.rls_domain, options_.h, options_.rls_band);
    for (const MaterialId material : body.materials()) {
      const MaterialMesh m = body.material_mesh(material);
      rls_->region(rls_->add_mesh_region(material, m, volume_matching_offset(*rls_, m))).adjacent = {kAir};
    }
    return;
  }
  if (options_.topology) memory_.surface.keep(SurfaceMesh(mesh_));  // the next pass estimates from S as the last one left it
  mesh_.append(body);
  for (const auto& [m, v] : material_volumes(body)) {  // restore_drift's target grows by it
    if (reference_.count(m)) reference_[m] += v;
  }
  ledger_.reset(mesh_);
}

// The RLS events of §7: small regions to particles, redistancing, rearrangement, L_R, and
// regions back to mesh.
void SurfaceTracker::update_regions(const VelocityField* u, double t) {
  const auto medium = [this](const Vec3& x) { return ether_at(x); };
  if (!rls_ || rls_->region_count() <= 1) return;
  // Before redistancing, which moves a region's interface by a fraction of h: the particle
  // takes the volume the region had.
  if (options_.particles.enabled && options_.particles.max_volume > 0) regions_to_particles(u, t);
  if (options_.rls_redistance) redistance_rls(*rls_);
  const int codes = rls_->region_count();
  std::vector<int> torn;  // the code each new region came from
  rearrange_regions(*rls_, &torn);
  share_torn_surfaces(torn, codes);
  // L_R (Eq. 5): the ether next to a region is filled by what S holds there, as the last
  // pass's field says at its nearest node (air where no pass ran), or by a container's solid.
  rls_->update_adjacent_materials(
      [&](int level, int node) -> MaterialId { return ether_at(rls_->grid().node_position(level, node)); });
  if (!options_.wrapping && !options_.interconversion.enabled) return;
  const std::vector<RegionMesh> contours = contour_regions(*rls_);  // the regions as they now stand
  if (options_.wrapping) choose_wrapping(contours);
  if (options_.interconversion.enabled) {
    const auto converted =
        regions_to_mesh(*rls_, contours, region_surfaces_, mesh_, options_.h, options_.interconversion, medium);
    for (int code : converted) region_surfaces_.erase(code);
    ledger_.record(VolumeStage::conversion, mesh_);
    conversions_.to_mesh += static_cast<int>(converted.size());
  }
}

namespace {

// The region half a cell inside the face abc of an outward surface (0: none, or a degenerate face).
int code_inside(const RegionalLevelSet& rls, const Vec3& a, const Vec3& b, const Vec3& c, double h) {
  const Vec3 n = (b - a).cross(c - a);
  return n.squaredNorm() > 0 ? rls.sample((a + b + c) / 3.0 - 0.5 * h * n.normalized()).code : 0;
}

// An S+ split into its connected pieces, each under the code of the region found on the inner
// side of most of its faces (0: none).
std::map<int, MaterialMesh> pieces_by_region(const MaterialMesh& surface, const RegionalLevelSet& rls, double h) {
  UnionFind sets(static_cast<int>(surface.positions.size()));
  for (const auto& t : surface.triangles) sets.unite(t[0], t[1]), sets.unite(t[0], t[2]);
  std::map<int, std::map<int, int>> votes;  // piece root -> code -> faces
  for (const auto& t : surface.triangles) {
    const auto& p = surface.positions;
    ++votes[sets.find(t[0])][code_inside(rls, p[t[0]], p[t[1]], p[t[2]], h)];
  }
  std::map<int, int> code_of;  // piece root -> code
  for (const auto& [root, count] : votes) {
    code_of[root] = std::max_element(count.begin(), count.end(), [](auto& x, auto& y) { return x.second < y.second; })->first;
  }
  std::map<int, MaterialMesh> out;
  std::map<std::pair<int, int>, int> index;  // (code, vertex) -> vertex of the code's piece
  for (const auto& t : surface.triangles) {
    const int code = code_of[sets.find(t[0])];
    MaterialMesh& m = out[code];
    m.material = surface.material;
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const auto [it, fresh] = index.try_emplace({code, t[k]}, static_cast<int>(m.positions.size()));
      if (fresh) m.positions.push_back(surface.positions[t[k]]);
      tri[k] = it->second;
    }
    m.triangles.push_back(tri);
  }
  return out;
}

}  // namespace

// Regions torn by rearrangement (`torn`: the source of each region from code `first` on): the
// source's S+ is shared out by pieces among it and its new regions; a region left without a
// piece is contoured from the RLS for the frame's exports.
void SurfaceTracker::share_torn_surfaces(const std::vector<int>& torn, int first) {
  std::set<int> sources(torn.begin(), torn.end());
  for (int source : sources) {
    const auto it = region_surfaces_.find(source);
    if (it == region_surfaces_.end()) continue;
    const MaterialMesh whole = std::move(it->second);
    region_surfaces_.erase(it);
    for (auto& [code, piece] : pieces_by_region(whole, *rls_, options_.h)) {
      const bool kin = code == source || (code >= first && torn[code - first] == source);
      if (kin) region_surfaces_[code] = std::move(piece);
    }
  }
}

// The regions whose film the next pass ruptures (wrapped once, no longer): the vertices of
// their contours that the film covers, S's surface within a mesh cell outside them (where the
// region sits in the bulk of the liquid, S is far).
std::vector<SurfaceTracker::FilmCap> SurfaceTracker::rupturing_films() const {
  std::vector<FilmCap> caps;
  if (!rls_ || !options_.particles.enabled) return caps;
  bool any = false;
  for (const RegionInfo& r : rls_->regions()) any = any || (r.wrapping < kFirstLiquid && r.wrapped_time > 0);
  if (!any) return caps;
  const std::vector<std::array<int, 3>> corners = triangle_corners(mesh_);
  const double film = 2 * options_.h;
  const TriangleGrid bins(mesh_.positions(), corners, film);
  for (const RegionMesh& r : contour_regions(*rls_)) {
    const RegionInfo& info = rls_->region(r.code);
    if (!(info.wrapping < kFirstLiquid && info.wrapped_time > 0) || r.mesh.triangles.empty()) continue;
    const auto& p = r.mesh.positions;
    std::vector<Vec3> normal(p.size(), Vec3::Zero());
    for (const auto& t : r.mesh.triangles) {
      const Vec3 n = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
      for (int v : t) normal[v] += n;
    }
    FilmCap cap{r.code, info.film, {}};
    for (size_t v = 0; v < p.size(); ++v) {
      if (normal[v].squaredNorm() == 0) continue;
      const Vec3 out = p[v] + options_.h * normal[v].normalized();
      if (bins.distance(out, film) < film) cap.positions.push_back(p[v]);
    }
    caps.push_back(std::move(cap));
  }
  return caps;
}

// §7: a ruptured film's droplets, at the places on the region's contour that no surface of S is
// near any more (the cap that the pass removed), one per contour vertex, of radius h/4: the
// film is an interface without thickness here, so its droplets are a token of it.
void SurfaceTracker::film_droplets(const std::vector<FilmCap>& caps, const VelocityField* u, double t) {
  const std::vector<std::array<int, 3>> corners = triangle_corners(mesh_);
  const TriangleGrid bins(mesh_.positions(), corners, 2 * options_.h);
  const double radius = 0.25 * options_.h, volume = 4.0 / 3.0 * M_PI * radius * radius * radius;
  std::vector<RemovedPiece> drops;
  for (const FilmCap& cap : caps) {
    if (std::binary_search(memory_.coupled_regions.begin(), memory_.coupled_regions.end(), cap.code) == false) continue;
    for (const Vec3& x : cap.positions) {
      if (bins.distance(x, options_.h) >= options_.h) drops.push_back({cap.liquid, volume, x});
    }
  }
  particle_stats_.film_droplets += static_cast<int>(drops.size());
  spawn_particles(particles_, drops, u, t, particle_stats_);
}

// §6.2: each region's film is the liquid with most contact, until its lifetime is over.
void SurfaceTracker::choose_wrapping(std::span<const RegionMesh> contours) {
  const auto medium = [this](const Vec3& x) { return ether_at(x); };
  for (const RegionMesh& r : contours) {
    RegionInfo& info = rls_->region(r.code);
    const bool alive = options_.wrap_lifetime <= 0 || info.wrapped_time < options_.wrap_lifetime;
    info.wrapping = alive && !r.mesh.triangles.empty() ? wrapping_material(r.mesh, options_.h, medium, true) : kAir;
    if (info.wrapping >= kFirstLiquid) info.film = info.wrapping;
  }
}

// §3.2: small smooth blocks trapped in a liquid, and small air pockets, leave S for the RLS
// (made here if the scene had none). The region's ether is the liquid it was trapped in.
void SurfaceTracker::blocks_to_regions() {
  std::vector<LiquidBlock> blocks = find_rls_blocks(mesh_, options_.h, options_.interconversion);
  // The cavity of an attached region is no air pocket: the region fills it (half a cell in
  // from most of its faces).
  const auto filled = [&](const MaterialMesh& pocket) {
    int in = 0;
    for (const auto& t : pocket.triangles) {
      const auto& p = pocket.positions;
      const int code = code_inside(*rls_, p[t[0]], p[t[1]], p[t[2]], options_.h);
      in += code > 0 && rls_->region(code).attached;
    }
    return 2 * in > static_cast<int>(pocket.triangles.size());
  };
  if (rls_) std::erase_if(blocks, [&](const LiquidBlock& b) { return b.mesh.material == kAir && filled(b.mesh); });
  if (blocks.empty()) return;
  if (!rls_) rls_.emplace(options_.rls_domain, options_.h, options_.rls_band);
  remove_blocks(mesh_, blocks);
  for (const LiquidBlock& b : blocks) {
    const int code = rls_->add_mesh_region(b.mesh.material, b.mesh, volume_matching_offset(*rls_, b.mesh));
    rls_->region(code).adjacent = {b.around};
  }
  ledger_.record(VolumeStage::conversion, mesh_);
  conversions_.to_rls += static_cast<int>(blocks.size());
}

// §7: isolated regions (only air around, as the last frame's L_R says) below the particle volume
// become particles; a region inside another liquid is that liquid's cavity and stays.
void SurfaceTracker::regions_to_particles(const VelocityField* u, double t) {
  const double limit = options_.particles.max_volume * std::pow(options_.h, 3);
  std::vector<RemovedPiece> pieces;
  std::vector<int> codes;
  for (const RegionMesh& r : contour_regions(*rls_)) {
    if (r.mesh.triangles.empty()) continue;
    const auto& around = rls_->region(r.code).adjacent;
    if (rls_->region(r.code).attached) continue;  // S holds its cavity
    if (std::any_of(around.begin(), around.end(), [](MaterialId m) { return m >= kFirstLiquid; })) continue;
    const double volume = enclosed_volume(r.mesh.positions, r.mesh.triangles);
    if (!(volume > 0 && volume < limit)) continue;
    Vec3 centroid = Vec3::Zero();
    for (const Vec3& x : r.mesh.positions) centroid += x;
    pieces.push_back({r.mesh.material, volume, centroid / static_cast<double>(r.mesh.positions.size())});
    codes.push_back(r.code);
  }
  if (codes.empty()) return;
  remove_regions(*rls_, codes);
  spawn_particles(particles_, pieces, u, t, particle_stats_);
}

namespace {

// S+ (§6.1): a region inside one liquid of S is a cavity of that liquid's export, so no two
// materials' exported volumes overlap; the liquid, or air where there is none. (A region that
// meets S is contoured into S by the pass, or stays attached with its cavity in S, so it has one
// ether material or none; a wrapped region is a cavity of its film's liquid.)
MaterialId cavity_of(const RegionalLevelSet& rls, const RegionMesh& r) {
  const RegionInfo& info = rls.region(r.code);
  if (info.wrapping >= kFirstLiquid && info.wrapping != r.mesh.material) return info.wrapping;  // its film's liquid (§6.2)
  // A container's wall beside it is no liquid to carve (what lies inside the wall is no export's).
  std::vector<MaterialId> around = info.adjacent;
  std::erase(around, kSolid);
  return around.size() == 1 && around[0] >= kFirstLiquid && around[0] != r.mesh.material ? around[0] : kAir;
}

}  // namespace

SurfaceMesh FrameSurfaces::as_mesh() const {
  SurfaceMesh out;
  for (const MaterialMesh& m : materials) {
    SurfaceMesh part;
    for (const Vec3& p : m.positions) part.add_vertex(p, m.material);
    for (const auto& t : m.triangles) part.add_triangle(t[0], t[1], t[2], m.material);
    out.append(part);
  }
  return out;
}

void SurfaceTracker::take_region_surfaces() {
  if (!surfaces_in_s_) return;
  KeptSurface& kept = memory_.surface;  // the next pass estimates from S as this one left it
  if (options_.topology && !(kept.has_positions && kept.has_triangles)) kept.keep(SurfaceMesh(mesh_));
  region_surfaces_ = region_surfaces();
  // Named as the pass's field names them, so that its distances find them.
  for (Triangle& t : kept.triangles) {
    if (is_region_surface(t.material)) t.material = rls_->region(memory_.region_surfaces.at(t.material - kRegionSurface)).material;
  }
  surfaces_in_s_ = false;
  mesh_.remove_triangles([](const Triangle& t) { return is_region_surface(t.material); });
}

std::map<int, MaterialMesh> SurfaceTracker::region_surfaces() const {
  if (!surfaces_in_s_) return region_surfaces_;
  std::map<int, MaterialMesh> out;
  const std::vector<int>& codes = memory_.region_surfaces;
  for (MaterialId m : mesh_.materials()) {
    if (!is_region_surface(m)) continue;
    const int code = codes.at(m - kRegionSurface);
    MaterialMesh surface = mesh_.material_mesh(m);
    surface.material = rls_->region(code).material;
    out[code] = std::move(surface);
  }
  return out;
}

namespace {

// How an export treats a region: attached ones with their S+ (S holds their cavity) as S; the
// others contoured, with their cavity in the liquid around them (cavity_of).
struct RegionParts {
  std::map<int, MaterialMesh> attached;  ///< S+ by code
  std::vector<RegionMesh> contoured;     ///< the others, with `cavity` each
  std::vector<MaterialId> cavity;
};

RegionParts region_parts(const std::optional<RegionalLevelSet>& rls, std::map<int, MaterialMesh> surfaces) {
  RegionParts out;
  if (!rls || rls->region_count() <= 1) return out;
  for (auto& [code, m] : surfaces) {
    if (rls->region(code).attached) out.attached[code] = std::move(m);
  }
  for (RegionMesh& r : contour_regions(*rls)) {
    if (r.mesh.triangles.empty() || out.attached.count(r.code)) continue;
    // An attached region without S+ (its pass did not contour it) has its cavity in S already.
    out.cavity.push_back(rls->region(r.code).attached ? kAir : cavity_of(*rls, r));
    out.contoured.push_back(std::move(r));
  }
  return out;
}

}  // namespace

FrameSurfaces SurfaceTracker::extract() const {
  std::map<MaterialId, MaterialMesh> by_material;
  auto append = [&](MaterialId m, const MaterialMesh& part, bool reversed) {
    MaterialMesh& dst = by_material[m];
    dst.material = m;
    const int base = static_cast<int>(dst.positions.size());
    dst.positions.insert(dst.positions.end(), part.positions.begin(), part.positions.end());
    for (const auto& t : part.triangles) {
      dst.triangles.push_back(reversed ? std::array<int, 3>{t[0] + base, t[2] + base, t[1] + base}
                                       : std::array<int, 3>{t[0] + base, t[1] + base, t[2] + base});
    }
  };
  for (MaterialId m : mesh_.materials()) {
    if (!is_region_surface(m)) by_material[m] = mesh_.material_mesh(m);
  }
  const RegionParts parts = region_parts(rls_, region_surfaces());
  std::map<MaterialId, int> from_s;  // vertices each material's part of S has
  for (const auto& [m, mesh] : by_material) from_s[m] = static_cast<int>(mesh.positions.size());
  // S+ of attached regions (on the h lattice of the pass's grid, whose origin lies on a multiple
  // of 4h: the RLS's own lattice where the domain starts on one too).
  for (const auto& [code, m] : parts.attached) append(m.material, m, false);
  for (size_t i = 0; i < parts.contoured.size(); ++i) {
    const MaterialMesh& r = parts.contoured[i].mesh;
    if (r.material >= kFirstLiquid) append(r.material, r, false);  // a bubble is only a cavity
    if (parts.cavity[i] != kAir) append(parts.cavity[i], r, true);
  }
  FrameSurfaces out;
  for (auto& [m, mesh] : by_material) {
    out.rls_first_vertex.push_back(from_s.count(m) ? from_s[m] : 0);
    out.materials.push_back(std::move(mesh));
  }
  if (rls_) out.rls_origin = rls_->grid().origin(), out.rls_h = rls_->grid().h();
  out.particles = particles_;
  return out;
}

std::map<MaterialId, double> SurfaceTracker::liquid_volumes() const {
  std::map<MaterialId, double> v;
  for (const auto& [m, volume] : material_volumes(mesh_)) {
    if (!is_region_surface(m)) v[m] += volume;
  }
  for (const Particle& p : particles_) v[p.material] += particle_volume(p);
  const RegionParts parts = region_parts(rls_, region_surfaces());
  for (const auto& [code, m] : parts.attached) v[m.material] += enclosed_volume(m.positions, m.triangles);
  for (size_t i = 0; i < parts.contoured.size(); ++i) {
    const MaterialMesh& r = parts.contoured[i].mesh;
    const double volume = enclosed_volume(r.positions, r.triangles);
    if (r.material >= kFirstLiquid) v[r.material] += volume;
    if (parts.cavity[i] != kAir) v[parts.cavity[i]] -= volume;
  }
  return v;
}

double SurfaceTracker::max_speed(const VelocityField& u, double t) const {
  double v = 0.0;
  for (const Vec3& p : mesh_.positions()) v = std::max(v, u.at(p, t).norm());
  if (rls_ && rls_->region_count() > 1) {
    const Srg& g = rls_->grid();
    const auto& vals = rls_->values()[Srg::kFinest];
    for (int i = 0; i < g.node_count(Srg::kFinest); ++i) {
      if (vals[i].d < 2 * g.h()) v = std::max(v, u.at(g.node_position(Srg::kFinest, i), t).norm());
    }
  }
  return v;
}

}  // namespace meniscus::tracker
