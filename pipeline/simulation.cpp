// One frame of the simulation, as data: the stages of Alg. 1 in order, each timed, and the
// frame's surfaces and statistics handed out for the sinks.
#include "pipeline/simulation.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "base/binary_stream.hpp"
#include "base/check.hpp"
#include "base/stopwatch.hpp"
#include "pipeline/render_bridge.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/volume_ledger.hpp"

namespace meniscus::pipeline {
namespace {

void check_mesh(const tracker::SurfaceMesh& mesh, const std::string& when) {
  const auto report = tracker::validate(mesh);
  MENISCUS_CHECK(report.ok(), "--check after " + when + ": " + report.first_defect());
}

// Validates the initial surfaces before anything expensive (the fluid solver) is built.
tracker::SurfaceTracker make_tracker(const SceneDesc& scene, InitialSurfaces& initial, bool check) {
  if (check) check_mesh(initial.liquids, "building the bodies");
  tracker::TrackerOptions options = scene.tracker.options;
  options.check = check;  // the tracker validates after each of its topology passes
  // §7 particles: ballistic under the fluid's gravity, with buoyancy from the phases' densities.
  auto& particles = options.particles;
  particles.domain = scene.domain;
  if (scene.velocity.type == VelocityType::fluid) {
    particles.ballistic = true;
    particles.absorb = true;
    particles.gravity = scene.velocity.fluid.gravity;
    particles.density = phase_densities(scene);
  }
  options.rls_domain = scene.domain;  // where blocks that turn into RLS regions live
  options.rls_band = scene.tracker.rls_band;
  return tracker::SurfaceTracker(std::move(initial.liquids), std::move(initial.rls), options);
}

// The area of the triangles of `mesh` contoured from RLS regions: those on vertices from `first` on.
double rls_area(const tracker::MaterialMesh& mesh, int first) {
  std::vector<std::array<int, 3>> from_rls;
  for (const auto& t : mesh.triangles) {
    if (t[0] >= first && t[1] >= first && t[2] >= first) from_rls.push_back(t);
  }
  return from_rls.empty() ? 0.0 : tracker::surface_area(mesh.positions, from_rls);
}

}  // namespace

Simulation::Simulation(const SceneDesc& scene, InitialSurfaces initial, const SimulationOptions& options)
    : scene_(scene),
      check_(options.check),
      solids_(std::make_shared<const std::vector<SolidMesh>>(std::move(initial.solids))),
      tracker_(make_tracker(scene, initial, options.check)),
      velocity_(scene, *solids_),
      later_(std::move(initial.later)) {
  // Particles bounce off the fluid's containers (velocity_ lives as long as the tracker).
  if (const fluid::SolidFractions* walls = velocity_.solids()) {
    tracker_.set_particle_solids([walls](const Vec3& x) { return walls->distance(x); },
                                 [walls](const Vec3& x) { return walls->normal(x); });
  }
}

void Simulation::step() {
  const double frame_dt = 1.0 / scene_.time.fps;
  advance_ = velocity_.advance_frame(tracker_, time_, frame_dt);
  ++frame_;
  time_ = frame_ * frame_dt;
  Stopwatch watch;
  if (scene_.tracker.options.topology) {
    topology_ = tracker_.resolve_topology(&velocity_.field(), time_);
    advance_.seconds.emplace_back("topology", watch.lap());
  }
  tracker_.improve_and_convert(&velocity_.field(), time_);
  particle_stats_ = tracker_.take_particle_stats();
  conversions_ = tracker_.take_conversion_stats();
  advance_.seconds.emplace_back("improve", watch.lap());
  add_later_bodies();
  volume_changes_ = tracker_.take_volume_changes();
  if (check_) check_mesh(tracker_.mesh(), "advection to frame " + std::to_string(frame_));
}

// A body with a start time joins S (or the RLS) at its frame, BodyDesc::start_frame, so that a
// run resumed from any checkpoint adds it at the same frame.
void Simulation::add_later_bodies() {
  for (const InitialSurfaces::Later& b : later_) {
    if (b.frame != frame_) continue;
    tracker_.add_liquid(b.mesh, b.rls);
    for (const auto& [m, v] : tracker::material_volumes(b.mesh)) velocity_.add_liquid_volume(m, v);
  }
}

void Simulation::save_state(BinaryWriter& out) const {
  out.put(frame_);
  tracker_.save_state(out);
  velocity_.save_state(out);
}

void Simulation::load_state(BinaryReader& in) {
  const int frame = in.get<int>();
  if (frame < 0 || frame >= scene_.time.frames) throw std::runtime_error("frame out of the scene's range");
  tracker_.load_state(in);
  velocity_.load_state(in);
  if (in.left() != 0) throw std::runtime_error("bytes left over after the state");
  frame_ = frame;
  time_ = frame_ * (1.0 / scene_.time.fps);
  advance_ = {};
  particle_stats_ = {};
  conversions_ = {};
  topology_.reset();
  volume_changes_.clear();
}

Frame Simulation::frame() const {
  Frame f;
  f.index = frame_;
  f.time = time_;
  f.substeps = advance_.substeps;
  f.surfaces = tracker_.extract();
  f.solids = solids_;
  f.velocity = &velocity_.field();
  f.stats = stats_of(f.surfaces);
  return f;
}

FrameStats Simulation::stats_of(const tracker::FrameSurfaces& surfaces) const {
  FrameStats st;
  st.frame = frame_;
  st.time = time_;
  st.substeps = advance_.substeps;
  // Every liquid with a mesh or particles, in id order.
  std::map<tracker::MaterialId, const tracker::MaterialMesh*> liquids;
  std::map<tracker::MaterialId, int> first_rls;  // each mesh's first vertex contoured from the RLS
  for (size_t i = 0; i < surfaces.materials.size(); ++i) {
    const tracker::MaterialMesh& m = surfaces.materials[i];
    liquids[m.material] = &m;
    if (i < surfaces.rls_first_vertex.size()) first_rls[m.material] = surfaces.rls_first_vertex[i];
  }
  for (const tracker::Particle& p : surfaces.particles) liquids.try_emplace(p.material, nullptr);
  for (const auto& [id, mesh] : liquids) {
    MaterialStats ms;
    ms.name = scene_.materials[scene_material_of(scene_, id)].name;
    if (mesh) {
      ms.triangles = static_cast<int>(mesh->triangles.size());
      ms.volume = tracker::enclosed_volume(mesh->positions, mesh->triangles);
      ms.area = tracker::surface_area(mesh->positions, mesh->triangles);
      ms.rls_area = rls_area(*mesh, first_rls.count(id) ? first_rls.at(id) : static_cast<int>(mesh->positions.size()));
    }
    for (const tracker::Particle& p : surfaces.particles) {
      if (p.material != id) continue;
      ++ms.particles;
      ms.particle_volume += tracker::particle_volume(p);
    }
    if (frame_ > 0) {
      const auto it = volume_changes_.find(id);
      ms.volume_change = it != volume_changes_.end() ? it->second : tracker::StageVolumes{};
    }
    st.materials.push_back(std::move(ms));
  }
  st.seconds = advance_.seconds;
  st.fluid = advance_.fluid;
  // Frame 0 is the initial state: no quality pass has run yet.
  if (frame_ > 0 && scene_.tracker.options.mesh_quality) st.quality = tracker_.last_quality();
  st.topology = topology_;
  if (particle_stats_.any() || !surfaces.particles.empty()) st.particles = particle_stats_;
  if (frame_ > 0 && scene_.tracker.options.interconversion.enabled) st.interconversion = conversions_;
  return st;
}

}  // namespace meniscus::pipeline
