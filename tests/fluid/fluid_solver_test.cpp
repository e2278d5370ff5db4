// The multi-phase fluid solver: hydrostatic rest (open, in a cup with a gap at the wall, in a
// sealed container), divergence after projection (with solids and a 1000:1 density jump), no
// flow through container walls, the Rayleigh-Taylor linear growth rate, and buoyant rise of a
// light drop and of an air bubble.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "tracker/advect_mesh.hpp"
#include "tracker/cell_materials.hpp"
#include "tracker/fluid/fluid_solver.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/surface_tracker.hpp"

namespace meniscus::fluid {
namespace {

using tracker::CellMaterials;
using tracker::kAir;
using tracker::kFirstLiquid;
using tracker::MaterialId;

CellGrid box_grid(const Vec3& size, double dx) { return CellGrid::covering(Aabb{Vec3::Zero(), size}, dx); }

// Materials from a level-set description: material(x), and a signed function whose zero set
// is the interface, for the crossings (linear interpolation between cell centres).
CellMaterials analytic_materials(const CellGrid& g, const std::function<MaterialId(const Vec3&)>& material,
                                 const std::function<double(const Vec3&)>& phi) {
  CellMaterials cm;
  cm.grid = g;
  cm.material.resize(g.count());
  for (auto& c : cm.crossing) c.assign(g.count(), -1.0f);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) cm.material[g.index(i, j, k)] = material(g.center(i, j, k));
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const tracker::Ijk c{i, j, k};
        for (int a = 0; a < 3; ++a) {
          tracker::Ijk d = c;
          if (++d[a] >= g.n[a]) continue;
          const int c0 = g.index(i, j, k), c1 = g.index(d[0], d[1], d[2]);
          if (cm.material[c0] == cm.material[c1]) continue;
          const double p0 = phi(g.center(i, j, k)), p1 = phi(g.center(d[0], d[1], d[2]));
          cm.crossing[a][c0] = p0 != p1 ? static_cast<float>(std::clamp(p0 / (p0 - p1), 0.0, 1.0)) : 0.5f;
        }
      }
  return cm;
}

// An open cup standing on `axis_base` (inner radius, wall and base thickness, rim at y = 0.8) as
// a solid signed distance, negative inside the wall ring and the base.
std::function<double(const Vec3&)> cup_sdf(const Vec3& axis_base, double inner, double wall) {
  return [=](const Vec3& x) {
    const double r = std::hypot(x[0] - axis_base[0], x[2] - axis_base[2]);
    const double ring = std::max(r - (inner + wall), inner - r);
    const double base = std::max(r - (inner + wall), std::abs(x[1] - (axis_base[1] - wall / 2)) - wall / 2);
    return std::min(std::max(ring, x[1] - 0.8), base);
  };
}

TEST(FluidSolver, StratifiedColumnStaysAtRest) {
  const CellGrid g = box_grid(Vec3(1, 1, 1), 1.0 / 16);
  // Water below 0.3, oil to 0.6, air above; interfaces off the cell centres.
  const auto mat = [](const Vec3& x) { return x[1] < 0.3 ? kFirstLiquid : x[1] < 0.6 ? kFirstLiquid + 1 : kAir; };
  const auto phi = [](const Vec3& x) { return std::abs(x[1] - 0.3) < std::abs(x[1] - 0.6) ? x[1] - 0.3 : x[1] - 0.6; };
  const CellMaterials cm = analytic_materials(g, mat, phi);
  FluidOptions opt;
  FluidSolver solver(g, {0, 1.2, 1000, 800}, SolidFractions(g, nullptr, true), opt);
  for (int s = 0; s < 100; ++s) solver.step(cm, s * 0.01, 0.01);
  EXPECT_LT(solver.max_speed(), 1e-4 * std::sqrt(9.81 * 1.0));
  EXPECT_GT(solver.last_step().core_blocks, 0);
}

// Random velocity, one projection: the divergence that remains, relative to before.
TEST(FluidSolver, ProjectionLeavesNoDivergenceNextToSolidsAndAcrossA1000To1Jump) {
  const CellGrid g = box_grid(Vec3(1, 1, 1), 1.0 / 24);
  const Vec3 ball(0.5, 0.35, 0.5);
  const auto mat = [](const Vec3& x) { return x[1] < 0.55 ? kFirstLiquid : kAir; };
  const auto phi = [](const Vec3& x) { return x[1] - 0.55; };
  const CellMaterials cm = analytic_materials(g, mat, phi);
  const SolidFractions solids(g, [&](const Vec3& x) { return (x - ball).norm() - 0.17; }, false);
  FluidOptions opt;
  opt.gravity = Vec3::Zero();
  FluidSolver solver(g, {0, 1.0, 1000}, solids, opt);
  solver.step(cm, 0, 0.01);  // lays out the blocks
  MacVelocity& vel = solver.mutable_velocity();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1, 1);
  for (auto& c : vel.u)
    for (double& v : c) v = uni(rng);
  ProjectionInput in{&cm, &solver.density(), &solver.solids(), &solver.core_blocks(), Vec3::Zero()};
  std::vector<double> p;
  PcgOptions pcg;
  pcg.tolerance = 1e-9;
  const ProjectionStats st = project(vel, p, in, 0.01, pcg);
  EXPECT_TRUE(st.solve.converged) << st.solve.iterations;
  EXPECT_GT(st.divergence_before, 10.0);
  EXPECT_LT(st.divergence_after, 1e-6 * st.divergence_before) << st.divergence_after;
  // Cells next to the ball (partial open fractions) are among the solved ones.
  EXPECT_LT(max_divergence(vel, in), 1e-6 * st.divergence_before);
}

// Water pushed hard sideways inside a cylindrical cup with air outside it: passive particles
// carried by the flow never leave the cup.
TEST(FluidSolver, NoFlowThroughContainerWalls) {
  const CellGrid g = box_grid(Vec3(1, 1, 1), 1.0 / 24);
  const Vec3 axis_base(0.5, 0.1, 0.5);
  const double inner = 0.3, wall = 0.08;
  const auto cup = cup_sdf(axis_base, inner, wall);
  const auto mat = [&](const Vec3& x) {
    const double r = std::hypot(x[0] - axis_base[0], x[2] - axis_base[2]);
    return r < inner && x[1] > axis_base[1] && x[1] < 0.6 ? kFirstLiquid : kAir;
  };
  const CellMaterials cm = analytic_materials(g, mat, [&](const Vec3& x) { return x[1] - 0.6; });
  FluidOptions opt;
  opt.gravity = Vec3(-6.0, -9.81, 3.0);
  FluidSolver solver(g, {0, 1.2, 1000}, SolidFractions(g, cup, true), opt);
  std::vector<Vec3> particles;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1, 1);
  while (particles.size() < 400) {
    const Vec3 x = axis_base + Vec3(uni(rng) * inner, 0.25 + 0.2 * uni(rng), uni(rng) * inner);
    if (std::hypot(x[0] - 0.5, x[2] - 0.5) < inner - 0.02) particles.push_back(x);
  }
  double fastest = 0;
  for (int s = 0; s < 40; ++s) {
    solver.step(cm, s * 0.005, 0.005);
    fastest = std::max(fastest, solver.max_speed());
    for (Vec3& x : particles) {
      const Vec3 mid = x + 0.0025 * solver.velocity().sample(x);
      x += 0.005 * solver.velocity().sample(mid);
    }
  }
  EXPECT_GT(fastest, 0.2);  // the water did move
  double worst = 0;
  for (const Vec3& x : particles) worst = std::max(worst, std::hypot(x[0] - 0.5, x[2] - 0.5) - inner);
  // Trilinear sampling of partially open faces lets a particle graze into the wall by about a
  // cell; none may get through it.
  EXPECT_LT(worst, 0.75 * wall) << "a particle went " << worst << " into the wall";
}

// Water standing in a cup with an air gap of under a cell between it and the wall: the solver
// fills the gap (and the cells centred in the wall) with water, and their free surface must
// continue the water's beside them, off the cell centres, or the density faces tilt against
// gravity and the water boils.
TEST(FluidSolver, WaterRestsInACupWithAGapAtTheWall) {
  const double dx = 1.0 / 24;
  const CellGrid g = box_grid(Vec3(1, 1, 1), dx);
  const Vec3 axis_base(0.5, 0.1, 0.5);
  const double inner = 0.3, wall = 0.1, gap = 0.6 * dx, top = 0.57;
  const auto cup = cup_sdf(axis_base, inner, wall);
  const auto mat = [&](const Vec3& x) {
    const double r = std::hypot(x[0] - axis_base[0], x[2] - axis_base[2]);
    return r < inner - gap && x[1] > axis_base[1] && x[1] < top ? kFirstLiquid : kAir;
  };
  const CellMaterials cm = analytic_materials(g, mat, [&](const Vec3& x) { return x[1] - top; });
  FluidSolver solver(g, {0, 1.2, 1000}, SolidFractions(g, cup, true), FluidOptions{});
  for (int s = 0; s < 50; ++s) solver.step(cm, s * 0.01, 0.01);
  EXPECT_GT(solver.last_step().gap_cells, 0);
  EXPECT_GT(solver.last_step().sliver_cells, 0);
  EXPECT_LT(solver.max_speed(), 1e-3 * std::sqrt(9.81 * 1.0)) << solver.max_speed();
}

// A sealed container (two spherical bulbs joined by a neck, the paper's Fig. 15) in a closed
// domain: the air inside it and the air outside are two separate pure-Neumann regions, each
// with its own pressure constant. Water resting in the lower bulb stays at rest.
TEST(FluidSolver, WaterRestsInASealedDoubleBulb) {
  const CellGrid g = box_grid(Vec3(1, 1, 1), 1.0 / 32);
  const Vec3 lo(0.5, 0.32, 0.5), hi(0.5, 0.68, 0.5);
  const double R = 0.17, neck = 0.06, wall = 0.07;
  const auto cavity = [&](const Vec3& x) {
    const double rr = std::hypot(x[0] - 0.5, x[2] - 0.5);
    const double dr = rr - neck, dy = std::abs(x[1] - 0.5) - 0.18;
    const double n = std::hypot(std::max(dr, 0.0), std::max(dy, 0.0)) + std::min(std::max(dr, dy), 0.0);
    return std::min({(x - lo).norm() - R, (x - hi).norm() - R, n});
  };
  const auto shell = [&](const Vec3& x) { return std::max(-cavity(x), cavity(x) - wall); };
  const auto mat = [&](const Vec3& x) { return cavity(x) < 0 && x[1] < 0.3 ? kFirstLiquid : kAir; };
  const CellMaterials cm = analytic_materials(g, mat, [](const Vec3& x) { return x[1] - 0.3; });
  FluidSolver solver(g, {0, 1.2, 1000}, SolidFractions(g, shell, false), FluidOptions{});
  double after_10 = 0;
  for (int s = 0; s < 50; ++s) {
    solver.step(cm, s * 0.01, 0.01);
    if (s == 9) after_10 = solver.max_speed();
  }
  // The free surface meets the curved wall in cut cells; the cells centred in the wall take
  // the water's phase and its free surface's height, and nothing moves.
  EXPECT_LT(solver.max_speed(), 1e-3 * std::sqrt(9.81 * 1.0)) << solver.max_speed();
  EXPECT_LE(solver.max_speed(), 1.01 * after_10);
}

}  // namespace
}  // namespace meniscus::fluid

namespace meniscus::fluid {
namespace {

// Couples the solver to the tracker's explicit meshes: each substep the tracker reports the
// material of every cell, the solver steps, the tracker moves S with the new velocity.
struct Coupled {
  tracker::SurfaceTracker tracker;
  tracker::CellMaterialSampler sampler;
  FluidSolver solver;
  double t = 0;
  void step(double dt) {
    solver.step(sampler.sample(tracker.mesh(), tracker.rls()), t, dt);
    tracker.advance(solver.velocity(), t, dt);
    t += dt;
  }
};

// Heavy (3) over light (1) with a single-mode perturbation a0 cos(k x), k = 2 pi / width:
// linear theory (inviscid, deep layers) grows it as exp(sqrt(A g k) t), A = 1/2.
TEST(FluidSolver, RayleighTaylorGrowsAtTheLinearRate) {
  const double dx = 1.0 / 32, a0 = 0.004, width = 1.0;
  const CellGrid g = box_grid(Vec3(width, 2, 4 * dx), dx);
  // Two liquids sharing the perturbed interface: the same lattice gives both copies the same
  // vertices, which then move identically.
  tracker::SurfaceMesh heavy = tracker::make_box(Vec3(0, 1, 0), Vec3(width, 2, 4 * dx), dx / 2, kFirstLiquid + 1);
  heavy.append(tracker::make_box(Vec3(0, 0, 0), Vec3(width, 1, 4 * dx), dx / 2, kFirstLiquid));
  const double k = 2 * M_PI / width;
  std::vector<int> interface;
  for (int v = 0; v < heavy.vertex_count(); ++v) {
    Vec3& x = heavy.mutable_positions()[v];
    if (std::abs(x[1] - 1) < 1e-9) {
      x[1] += a0 * std::cos(k * x[0]);
      interface.push_back(v);
    }
  }
  FluidOptions opt;
  Coupled sim{tracker::SurfaceTracker(std::move(heavy)), tracker::CellMaterialSampler(g),
              FluidSolver(g, {0, 1.0, 1.0, 3.0}, SolidFractions(g, nullptr, false), opt)};
  const auto amplitude = [&] {
    double lo = 1e9, hi = -1e9;
    for (int v : interface) lo = std::min(lo, sim.tracker.mesh().positions()[v][1]), hi = std::max(hi, sim.tracker.mesh().positions()[v][1]);
    return 0.5 * (hi - lo);
  };
  // Least-squares slope of log(amplitude) over the linear regime, after the start-up
  // transient (cosh -> exp) and before the amplitude reaches a tenth of... the wavelength / 16.
  std::vector<std::pair<double, double>> samples;
  const double sigma = std::sqrt(0.5 * 9.81 * k);
  while (sim.t < 0.6) {
    sim.step(0.004);
    const double a = amplitude();
    if (sim.t > 1.5 / sigma && a < width / 16) samples.emplace_back(sim.t, std::log(a));
    if (a >= width / 16) break;
  }
  ASSERT_GE(samples.size(), 10u);
  double st = 0, sl = 0, stt = 0, stl = 0;
  for (const auto& [t, l] : samples) st += t, sl += l, stt += t * t, stl += t * l;
  const double n = samples.size();
  const double rate = (n * stl - st * sl) / (n * stt - st * st);
  std::printf("Rayleigh-Taylor: fitted growth rate %.3f /s, linear theory sqrt(A g k) = %.3f /s (%.1f%%)\n", rate, sigma,
              100 * (rate / sigma - 1));
  EXPECT_NEAR(rate, sigma, 0.15 * sigma);
}

// Rise of a sphere of density rho inside a water tank in 0.2 s.
double rise_in_water(double rho) {
  const double dx = 1.0 / 24;
  const CellGrid g = box_grid(Vec3(1, 1.5, 1), dx);
  const Vec3 c(0.5, 0.4, 0.5);
  tracker::SurfaceMesh mesh = tracker::make_box(Vec3(0, 0, 0), Vec3(1, 1.2, 1), dx, kFirstLiquid);
  tracker::SurfaceMesh ball = tracker::make_icosphere(c, 0.15, dx / 2, kFirstLiquid + 1);
  mesh.append(ball, true, kFirstLiquid);  // the water's inner shell around the drop
  mesh.append(ball);
  FluidOptions opt;
  Coupled sim{tracker::SurfaceTracker(std::move(mesh)), tracker::CellMaterialSampler(g),
              FluidSolver(g, {0, 1.2, 1000, rho}, SolidFractions(g, nullptr, true), opt)};
  // Volume centroid (vertices slide along a moving drop's surface, so their mean does not follow it).
  const auto centre = [&]() -> Vec3 {
    const tracker::MaterialMesh m = sim.tracker.mesh().material_mesh(kFirstLiquid + 1);
    Vec3 sum = Vec3::Zero();
    double volume = 0;
    for (const auto& t : m.triangles) {
      const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c3 = m.positions[t[2]];
      const double v = a.dot(b.cross(c3)) / 6;
      volume += v;
      sum += v * (a + b + c3) / 4;
    }
    return sum / volume;
  };
  const double y0 = centre()[1];
  while (sim.t < 0.2 - 1e-9) sim.step(std::min(0.005, sim.solver.stable_dt()));
  return centre()[1] - y0;
}

TEST(FluidSolver, LightDropRisesAndAnAirBubbleRisesFaster) {
  const double drop = rise_in_water(900);
  const double bubble = rise_in_water(1.2);
  std::printf("rise in 0.2 s: oil drop (900) %.4f, air bubble (1.2) %.4f\n", drop, bubble);
  EXPECT_GT(drop, 0.002);
  EXPECT_GT(bubble, 3 * drop);
}

// The CFL limit counts the faces beside a liquid: air racing past, far from any liquid face,
// does not shorten the substep unless the scene asks for it (cfl_air) or the tracker samples
// the air (no surface layers).
TEST(FluidSolver, CflSpeedCountsTheFacesBesideALiquid) {
  const CellGrid g = box_grid(Vec3(1, 1, 1), 1.0 / 16);
  const auto mat = [](const Vec3& x) { return x[1] < 0.3 ? kFirstLiquid : kAir; };
  const CellMaterials cm = analytic_materials(g, mat, [](const Vec3& x) { return x[1] - 0.3; });
  const auto speeds = [&](FluidOptions opt) {
    FluidSolver solver(g, {0, 1.2, 1000}, SolidFractions(g, nullptr, true), opt);
    solver.step(cm, 0, 0.01);
    MacVelocity& v = solver.mutable_velocity();
    const long air = v.layout.offset(8, 9, 8), water = v.layout.offset(8, 2, 8);  // y faces at 0.56, 0.125
    EXPECT_GE(air, 0);
    EXPECT_GE(water, 0);
    v.u[1][air] = 5.0;
    v.u[1][water] = 0.5;
    return std::pair{solver.cfl_speed(cm), solver.max_speed()};
  };
  const auto [liquid, all] = speeds(FluidOptions{});
  EXPECT_NEAR(liquid, 0.5, 1e-3);
  EXPECT_NEAR(all, 5.0, 1e-3);
  FluidOptions with_air;
  with_air.cfl_air = true;
  EXPECT_NEAR(speeds(with_air).first, 5.0, 1e-3);
  FluidOptions no_layers;
  no_layers.surface_layers = 0;
  EXPECT_NEAR(speeds(no_layers).first, 5.0, 1e-3);
}

}  // namespace
}  // namespace meniscus::fluid
