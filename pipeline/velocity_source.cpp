// Velocity sources: analytic fields of tracker/fluid/, or the fluid solver, whose containers
// come from the scene's solid bodies.
#include "pipeline/velocity_source.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "base/binary_stream.hpp"
#include "pipeline/body_shapes.hpp"
#include "tracker/fluid/analytic_fields.hpp"
#include "base/stopwatch.hpp"

namespace meniscus::pipeline {
namespace {

// Inside test of a closed solid mesh on a lattice of half the fluid spacing, by the tracker's
// grid-scanning voxelization, as a sign-only distance (+-dx/4): the face fractions supersample
// it, and a face sample takes the nearest lattice point.
fluid::SolidSdf voxelized_solid(const tracker::MaterialMesh& mesh, const tracker::CellGrid& fluid) {
  tracker::CellGrid g;
  g.dx = 0.5 * fluid.dx;
  g.first_center = fluid.first_center - Vec3::Constant(0.25 * fluid.dx);
  for (int a = 0; a < 3; ++a) g.n[a] = 2 * fluid.n[a];
  tracker::SurfaceMesh s;
  tracker::MaterialMesh m = mesh;
  m.material = tracker::kFirstLiquid;
  s.append(m);
  const tracker::CellMaterials cm = tracker::CellMaterialSampler(g).sample(s, std::nullopt);
  auto inside = std::make_shared<std::vector<std::uint8_t>>(g.count());
  for (int c = 0; c < g.count(); ++c) (*inside)[c] = cm.material[c] != tracker::kAir;
  return [g, inside](const Vec3& x) {
    tracker::Ijk c;
    for (int a = 0; a < 3; ++a) {
      c[a] = std::clamp(static_cast<int>(std::lround((x[a] - g.first_center[a]) / g.dx)), 0, g.n[a] - 1);
    }
    return (*inside)[g.index(c[0], c[1], c[2])] ? -0.5 * g.dx : 0.5 * g.dx;
  };
}

// Union of the solid bodies as one signed distance, or nothing without solids.
fluid::SolidSdf solid_sdf(const SceneDesc& scene, const std::vector<SolidMesh>& solids, const tracker::CellGrid& g) {
  std::vector<fluid::SolidSdf> parts;
  for (const BodyDesc& b : scene.bodies) {
    if (scene.materials[b.material].kind == MaterialKind::solid && b.shape != BodyShape::mesh) {
      parts.push_back(body_sdf(b, scene.domain));
    }
  }
  for (const SolidMesh& s : solids) {
    if (s.shape == BodyShape::mesh) parts.push_back(voxelized_solid(s.mesh, g));
  }
  if (parts.empty()) return nullptr;
  return [parts](const Vec3& x) {
    double d = 1e30;
    for (const auto& f : parts) d = std::min(d, f(x));
    return d;
  };
}

}  // namespace

std::unique_ptr<tracker::VelocityField> make_velocity_field(const SceneDesc& scene) {
  const VelocityDesc& v = scene.velocity;
  switch (v.type) {
    case VelocityType::rotation:
      return std::make_unique<fluid::RotationField>(v.center, v.axis, v.period);
    case VelocityType::enright:
      return std::make_unique<fluid::EnrightField>(scene.domain, v.period);
    case VelocityType::curl_noise:
      return std::make_unique<fluid::CurlNoiseField>(scene.domain, v.curl_noise);
    case VelocityType::zones:
      return std::make_unique<fluid::ZonesField>(v.zones);
    case VelocityType::fluid:
      break;
  }
  return nullptr;
}

std::vector<double> phase_densities(const SceneDesc& scene) {
  std::vector<double> rho(tracker::kFirstLiquid, 0.0);
  for (const MaterialDesc& m : scene.materials) {
    if (m.kind == MaterialKind::solid) continue;
    if (static_cast<size_t>(m.id) >= rho.size()) rho.resize(m.id + 1, 0.0);
    rho[m.id] = m.density;
  }
  if (rho[tracker::kAir] <= 0) rho[tracker::kAir] = default_density(MaterialKind::air);
  return rho;
}

tracker::CellGrid fluid_grid(const SceneDesc& scene) {
  return tracker::CellGrid::covering(scene.domain, scene.domain.size().maxCoeff() / scene.fluid_resolution());
}

VelocitySource::VelocitySource(const SceneDesc& scene, const std::vector<SolidMesh>& solids)
    : scene_(scene), field_(make_velocity_field(scene)) {
  if (scene.velocity.type != VelocityType::fluid) return;
  const tracker::CellGrid g = fluid_grid(scene);
  sampler_.emplace(g);
  solver_.emplace(g, phase_densities(scene), fluid::SolidFractions(g, solid_sdf(scene, solids, g), scene.velocity.open_top),
                  scene.velocity.fluid);
  if (scene.velocity.volume_control > 0) volume_control_.emplace(scene.velocity.volume_control);
}

VelocitySource::~VelocitySource() = default;

const tracker::VelocityField& VelocitySource::field() const {
  return solver_ ? static_cast<const tracker::VelocityField&>(solver_->tracker_velocity()) : *field_;
}

void VelocitySource::save_state(BinaryWriter& out) const {
  if (solver_) solver_->save_state(out);
  if (volume_control_) volume_control_->save_state(out);
}

void VelocitySource::load_state(BinaryReader& in) {
  if (solver_) solver_->load_state(in);
  if (volume_control_) volume_control_->load_state(in);
}

FrameAdvance VelocitySource::advance_frame(tracker::SurfaceTracker& tracker, double t, double dt_frame) {
  FrameAdvance fa;
  if (!solver_) {
    // Analytic: fixed substeps, or enough that the fastest vertex moves at most cfl * h.
    int n = scene_.time.substeps;
    if (scene_.time.cfl > 0) {
      const double travel = tracker.max_speed(*field_, t) * dt_frame;
      n = std::max(n, static_cast<int>(std::ceil(travel / (scene_.time.cfl * scene_.h()))));
    }
    Stopwatch watch;
    for (int s = 0; s < n; ++s) tracker.advance(*field_, t + s * dt_frame / n, dt_frame / n);
    fa.substeps = n;
    fa.seconds.emplace_back("advect", watch.lap());
    return fa;
  }
  // Fluid: CFL-limited substeps (and at least time.substeps of them), each reading the
  // tracker's materials, stepping the solver, then moving the tracker with the new velocity.
  double s_materials = 0, s_advect = 0, s_forces = 0, s_project = 0, s_tracker = 0;
  FluidFrameStats figures;
  const double t_end = t + dt_frame;
  const double dt_max = dt_frame / scene_.time.substeps;
  double now = t;
  while (now < t_end - 1e-12 * dt_frame) {
    // Equal substeps over what is left of the frame, each within the CFL limit.
    Stopwatch watch;
    const tracker::CellMaterials cm = sampler_->sample(tracker.mesh(), tracker.rls());
    s_materials += watch.lap();
    const double remaining = t_end - now;
    const double speed = solver_->cfl_speed(cm);
    figures.cfl_speed = std::max(figures.cfl_speed, speed);
    const double limit = std::min(dt_max, solver_->stable_dt(speed));
    const double dt = remaining / std::max(1.0, std::ceil(remaining / limit - 1e-9));
    std::vector<double> targets;
    if (volume_control_) {
      targets = volume_control_->targets(tracker.liquid_volumes(),
                                         static_cast<int>(solver_->density().size()), dt);
    }
    solver_->step(cm, now, dt, targets);
    const fluid::FluidStepStats& st = solver_->last_step();
    s_advect += st.seconds_advect;
    s_forces += st.seconds_forces;
    s_project += st.seconds_project;
    figures.pressure_iterations += st.projection.solve.iterations;
    figures.worst_relative_residual = std::max(figures.worst_relative_residual, st.projection.solve.relative_residual);
    figures.worst_divergence = std::max(figures.worst_divergence, st.projection.divergence_after);
    figures.bfecc_clamped += st.clamped;
    watch.lap();
    tracker.advance(solver_->tracker_velocity(), now, dt);
    s_tracker += watch.lap();
    now += dt;
    ++fa.substeps;
    if (t_end - now < 1e-9 * dt_frame) now = t_end;
  }
  fa.seconds = {{"cell_materials", s_materials}, {"fluid_advect", s_advect}, {"fluid_forces", s_forces},
                {"fluid_project", s_project}, {"advect", s_tracker}};
  const fluid::FluidStepStats& last = solver_->last_step();
  figures.max_speed = solver_->max_speed();
  figures.unknowns = last.projection.unknowns;
  figures.stored_blocks = last.stored_blocks;
  figures.core_blocks = last.core_blocks;
  figures.memory_mb = solver_->memory_bytes() / 1048576.0;
  fa.fluid = figures;
  return fa;
}

}  // namespace meniscus::pipeline
