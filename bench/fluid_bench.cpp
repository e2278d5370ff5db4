// Fluid solver figures (tracker/fluid/): the pressure solve at 64^3 and 128^3 on an all-liquid
// box with a density interface and a free surface (iterations and seconds, warm-started versus
// cold, 1 versus 2 threads, plain CG for comparison), the solver's memory, and the cost split
// of a frame of a two-liquid scene (oil drop in water) coupled to the tracker.
//   build/bench/fluid_bench [solve|frame|all] [--quick]
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "tracker/cell_materials.hpp"
#include "tracker/fluid/fluid_solver.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/surface_tracker.hpp"

namespace {

using namespace meniscus;
using fluid::FluidSolver;
using tracker::CellGrid;

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

CellGrid box_grid(const Vec3& size, int n) { return CellGrid::covering(Aabb{Vec3::Zero(), size}, 1.0 / n); }

// Water below 0.4 with a tilted top, oil to 0.75, air above: the tilt makes the flow.
tracker::SurfaceMesh layered_liquids(double edge) {
  tracker::SurfaceMesh m = tracker::make_box(Vec3(0, 0, 0), Vec3(1, 0.4, 1), edge, tracker::kFirstLiquid);
  m.append(tracker::make_box(Vec3(0, 0.4, 0), Vec3(1, 0.75, 1), edge, tracker::kFirstLiquid + 1));
  for (Vec3& x : m.mutable_positions()) {
    if (std::abs(x.y() - 0.4) < 1e-9) x.y() += 0.08 * (x.x() - 0.5);
  }
  return m;
}

struct SolveFigures {
  int unknowns = 0, warm_iterations = 0, cold_iterations = 0, cg_iterations = 0;
  double warm_s = 0, cold_s = 0, cg_s = 0, memory_mb = 0, dense_mb = 0;
};

// A few coupled steps to get the flow going, then the next projection solved warm (from the
// last pressure), cold (from zero) and with plain CG, all on the same right-hand side.
SolveFigures pressure_solve(int n, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const CellGrid g = box_grid(Vec3::Ones(), n);
  tracker::SurfaceMesh mesh = layered_liquids(1.0 / n);
  const tracker::CellMaterialSampler sampler(g);
  const tracker::CellMaterials cm = sampler.sample(mesh, std::nullopt);
  fluid::FluidOptions opt;
  opt.pressure.tolerance = 1e-6;
  FluidSolver solver(g, {0, 1.2, 1000, 800}, fluid::SolidFractions(g, nullptr, true), opt);
  const double dt = 0.5 * solver.stable_dt();
  for (int s = 0; s < 3; ++s) solver.step(cm, s * dt, dt);
  const fluid::FluidMaterials phases = fluid::fluid_materials(cm, solver.solids());
  fluid::ProjectionInput in{&phases.cells, &solver.density(), &solver.solids(), &solver.core_blocks(), opt.gravity};
  fluid::MacVelocity u_star = solver.velocity();
  for (size_t o = 0; o < u_star.u[1].size(); ++o) u_star.u[1][o] += dt * opt.gravity.y();
  SolveFigures f;
  {
    fluid::MacVelocity u = u_star;
    std::vector<double> p = solver.pressure();
    const auto st = fluid::project(u, p, in, dt, opt.pressure);
    f.unknowns = st.unknowns;
    f.warm_iterations = st.solve.iterations;
    f.warm_s = st.seconds_solve;
  }
  {
    fluid::MacVelocity u = u_star;
    std::vector<double> p;
    const auto st = fluid::project(u, p, in, dt, opt.pressure);
    f.cold_iterations = st.solve.iterations;
    f.cold_s = st.seconds_solve;
  }
  if (n <= 64) {  // plain CG only where it finishes in seconds
    fluid::MacVelocity u = u_star;
    std::vector<double> p;
    fluid::PcgOptions cg = opt.pressure;
    cg.precondition = false;
    cg.max_iterations = 20000;
    const auto st = fluid::project(u, p, in, dt, cg);
    f.cg_iterations = st.solve.iterations;
    f.cg_s = st.seconds_solve;
  }
  f.memory_mb = solver.memory_bytes() / 1048576.0;
  f.dense_mb = solver.memory_bytes_dense(cm) / 1048576.0;
  return f;
}

void solve_table(bool quick) {
  std::printf("Pressure solve: water (1000) / oil (800) / air (1.2), free surface, tolerance 1e-6 (max-norm, relative)\n");
  std::printf("| res | threads | unknowns | warm it | warm s | cold it | cold s | plain CG it | plain CG s | sparse MB | dense inputs MB |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int n : quick ? std::vector<int>{32} : std::vector<int>{64, 128}) {
    for (int threads : {1, 2}) {
      const SolveFigures f = pressure_solve(n, threads);
      const std::string cg = f.cg_iterations ? std::to_string(f.cg_iterations) : "-";
      const std::string cg_s = f.cg_iterations ? std::to_string(f.cg_s).substr(0, 6) : "-";
      std::printf("| %d^3 | %d | %d | %d | %.3f | %d | %.3f | %s | %s | %.1f | %.1f |\n", n, threads, f.unknowns,
                  f.warm_iterations, f.warm_s, f.cold_iterations, f.cold_s, cg.c_str(), cg_s.c_str(), f.memory_mb,
                  f.dense_mb);
      std::fflush(stdout);
    }
  }
}

// Oil drop rising in water under air, coupled to the tracker: seconds per substep by stage.
void frame_split(bool quick) {
  const int n = quick ? 32 : 64;
  const CellGrid g = box_grid(Vec3(1, 1.25, 1), n);
  const double edge = 0.5 / n;
  tracker::SurfaceMesh mesh = tracker::make_box(Vec3(0, 0, 0), Vec3(1, 1.0, 1), edge, tracker::kFirstLiquid);
  const tracker::SurfaceMesh drop = tracker::make_icosphere(Vec3(0.5, 0.3, 0.5), 0.16, edge, tracker::kFirstLiquid + 1);
  mesh.append(drop, true, tracker::kFirstLiquid);
  mesh.append(drop);
  tracker::SurfaceTracker tr(std::move(mesh));
  const tracker::CellMaterialSampler sampler(g);
  FluidSolver solver(g, {0, 1.2, 1000, 900}, fluid::SolidFractions(g, nullptr, true), {});
  const int steps = quick ? 6 : 24;
  double s_mat = 0, s_adv = 0, s_forces = 0, s_build = 0, s_solve = 0, s_update = 0, s_tracker = 0, t = 0;
  long iterations = 0;
  for (int s = 0; s < steps; ++s) {
    const double dt = std::min(1.0 / 48, solver.stable_dt());
    double t0 = now();
    const tracker::CellMaterials cm = sampler.sample(tr.mesh(), tr.rls());
    s_mat += now() - t0;
    solver.step(cm, t, dt);
    const auto& st = solver.last_step();
    s_adv += st.seconds_advect;
    s_forces += st.seconds_forces;
    s_build += st.projection.seconds_build;
    s_solve += st.projection.seconds_solve;
    s_update += st.seconds_project - st.projection.seconds_build - st.projection.seconds_solve;
    iterations += st.projection.solve.iterations;
    t0 = now();
    tr.advance(solver.tracker_velocity(), t, dt);
    s_tracker += now() - t0;
    t += dt;
  }
  const double total = s_mat + s_adv + s_forces + s_build + s_solve + s_update + s_tracker;
  std::printf("\nFrame cost split: oil drop (900) in water (1000) under air, fluid %dx%dx%d, %d triangles, %d substeps to t = %.3f s\n",
              g.n[0], g.n[1], g.n[2], tr.mesh().triangle_count(), steps, t);
  std::printf("| stage | ms per substep | share |\n|---|---|---|\n");
  const std::pair<const char*, double> rows[] = {{"cell materials (voxelize + RLS)", s_mat},
                                                 {"velocity advection (BFECC)", s_adv},
                                                 {"forces", s_forces},
                                                 {"pressure: assemble", s_build},
                                                 {"pressure: MIC(0)-PCG", s_solve},
                                                 {"pressure: update + extrapolate", s_update},
                                                 {"tracker advection (RK3)", s_tracker}};
  for (const auto& [name, sec] : rows) std::printf("| %s | %.1f | %.0f%% |\n", name, 1e3 * sec / steps, 100 * sec / total);
  std::printf("| total | %.1f | |\n", 1e3 * total / steps);
  std::printf("mean PCG iterations %.1f; sparse storage %.1f MB (%d of %d blocks stored)\n", double(iterations) / steps,
              solver.memory_bytes() / 1048576.0, solver.last_step().stored_blocks, solver.velocity().layout.block_count());
}

}  // namespace

int main(int argc, char** argv) {
  std::string what = "all";
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) {
      quick = true;
    } else {
      what = argv[i];
    }
  }
  if (what != "all" && what != "solve" && what != "frame") {
    std::fprintf(stderr, "usage: fluid_bench [solve|frame|all] [--quick]\n");
    return 2;
  }
  if (what == "all" || what == "solve") solve_table(quick);
  if (what == "all" || what == "frame") frame_split(quick);
  return 0;
}
