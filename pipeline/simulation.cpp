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
  return tracker::SurfaceTracker(std::move(initial.liquids), std::move(initial.rls), options);
}

}  // namespace

Simulation::Simulation(const SceneDesc& scene, InitialSurfaces initial, const SimulationOptions& options)
    : scene_(scene),
      check_(options.check),
      solids_(std::make_shared<const std::vector<SolidMesh>>(std::move(initial.solids))),
      tracker_(make_tracker(scene, initial, options.check)),
      velocity_(scene, *solids_) {}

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
  tracker_.improve_and_convert();
  advance_.seconds.emplace_back("improve", watch.lap());
  volume_changes_ = tracker_.take_volume_changes();
  if (check_) check_mesh(tracker_.mesh(), "advection to frame " + std::to_string(frame_));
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
  for (const auto& m : surfaces.materials) {
    double area = 0;
    for (const auto& t : m.triangles) {
      area += 0.5 * (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]).norm();
    }
    st.materials.push_back({scene_.materials[scene_material_of(scene_, m.material)].name,
                            static_cast<int>(m.triangles.size()), tracker::enclosed_volume(m.positions, m.triangles), area, {}});
    if (frame_ > 0) {
      const auto it = volume_changes_.find(m.material);
      st.materials.back().volume_change = it != volume_changes_.end() ? it->second : tracker::StageVolumes{};
    }
  }
  st.seconds = advance_.seconds;
  st.fluid = advance_.fluid;
  // Frame 0 is the initial state: no quality pass has run yet.
  if (frame_ > 0 && scene_.tracker.options.mesh_quality) st.quality = tracker_.last_quality();
  st.topology = topology_;
  return st;
}

}  // namespace meniscus::pipeline
