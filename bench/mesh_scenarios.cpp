// Mesh-tracker scenario runs with the full tracker (RK3 advection, the topology pass of §5-§6.1
// every `--every N` steps (default 1: every step), and the §7 quality pass every step): the
// Enright deformation test, Zalesak's slotted sphere, a three-material Enright run, and a
// multi-material curl-noise run for the topology pass's cost. Prints volume change, triangle
// counts, time per step by stage, the fraction of cells remeshed, and writes previews to
// out/bench/.
//   build/bench/mesh_scenarios [enright|zalesak|enright3|curl|all] [--quick | --res N] [--every N] [--threads N]
//   [--no-necks] [--shed F]   (TopologyOptions::shed_erased, 0: erased liquid is lost)
//   [--no-tangled]            (TopologyOptions::tangled_on_h off: tangled sheets on the 2h cells)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>

#include <tbb/global_control.h>

#include "bench/bench_preview.hpp"
#include "render/preview.hpp"
#include "tracker/advect_mesh.hpp"
#include "tracker/fluid/analytic_fields.hpp"
#include "tracker/mesh_quality.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/regional_level_set.hpp"
#include "tracker/rls_contour.hpp"
#include "base/stopwatch.hpp"
#include "tracker/surface_tracker.hpp"
#include "tracker/voxelize.hpp"

namespace {

using namespace meniscus;

void write_preview(const tracker::SurfaceMesh& mesh, const std::string& file, const Vec3& eye, const Vec3& at) {
  render::RenderScene scene;
  scene.materials.push_back({"liquid", {0.9f, 0.35f, 0.25f}, 1.0f, 1.33f});
  render::RenderMesh m;
  m.material = 0;
  for (const auto& p : mesh.positions()) m.positions.push_back(p.cast<float>());
  for (const auto& t : mesh.triangles()) m.triangles.push_back({std::uint32_t(t.v[0]), std::uint32_t(t.v[1]), std::uint32_t(t.v[2])});
  scene.meshes.push_back(std::move(m));
  bench::write_preview_png(std::move(scene), file, eye, at);
}

double area(const tracker::SurfaceMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles()) {
    const auto& p = m.positions();
    a += 0.5 * (p[t.v[1]] - p[t.v[0]]).cross(p[t.v[2]] - p[t.v[0]]).norm();
  }
  return a;
}

double volume(const tracker::SurfaceMesh& m) {
  double v = 0;
  for (const auto& r : tracker::validate(m).materials) v += r.volume;
  return v;
}

Aabb unit() {
  Aabb b;
  b.extend(Vec3::Zero());
  b.extend(Vec3::Ones());
  return b;
}

// Stage seconds and topology figures summed over a run of the full tracker.
struct Run {
  double advect = 0, voxelize = 0, cell_test = 0, remesh = 0, quality = 0;
  tracker::StageVolumes volume;  // every material's volume change by stage, summed
  long long cells_tested = 0, cells_remeshed = 0;
  int passes = 0, events = 0, holes = 0, reverted = 0;
  double fraction() const { return cells_tested ? double(cells_remeshed) / cells_tested : 0.0; }
};

bool g_split_necks = true;  // --no-necks turns off the thin-neck marking of the cell test
double g_shed_erased = tracker::TopologyOptions{}.shed_erased;  // --shed F
bool g_tangled_on_h = true;  // --no-tangled: tangled sheets' marked cells on the 2h cells too

tracker::TrackerOptions tracker_options(double h) {
  tracker::TrackerOptions o;
  o.h = h;
  o.quality.passes = 1;
  o.topology_options.split_thin_necks = g_split_necks;
  o.topology_options.shed_erased = g_shed_erased;
  o.topology_options.tangled_on_h = g_tangled_on_h;
  return o;
}

// One step: advect, the topology pass when due, the quality pass.
void step(tracker::SurfaceTracker& tr, const tracker::VelocityField& u, double t, double dt, int i, int every, Run& run) {
  Stopwatch watch;
  tr.advance(u, t, dt);
  run.advect += watch.lap();
  if ((i + 1) % every == 0) {
    const tracker::TopologyStats ts = tr.resolve_topology(&u, t + dt);
    run.voxelize += ts.voxelize_seconds;
    run.cell_test += ts.estimate_seconds + ts.cell_test_seconds;
    run.remesh += ts.distance_seconds + ts.remesh_seconds;  // d_S is computed only for remeshing
    run.cells_tested += ts.cells_tested;
    run.cells_remeshed += ts.remesh.cells;
    run.events += ts.remesh.cells > 0;
    run.holes += ts.remesh.holes_filled;
    run.reverted += ts.remesh.reverted;
    ++run.passes;
    watch.lap();
  }
  tr.improve_and_convert();
  run.quality += watch.lap();
  for (const auto& [m, v] : tr.take_volume_changes()) {
    run.volume += v;
  }
}

// Enright: sphere r 0.15 at (0.35, 0.35, 0.35), T = 3, 300 RK3 steps of 0.01.
void enright(bool quick, int only, int every) {
  std::printf("\nEnright deformation, full mesh tracker (topology pass every %d step(s), quality every step), T = 3, dt = 0.01\n", every);
  std::printf("| res | V(T/2) %% | V(T) %% | V(T) change by stage %%: advection / topology / quality / cleanup | thickness 2V/A at T/2 (h) | triangles 0 / T/4 / T/2 / 3T/4 / T | s/step: advect / voxelize / cell test / remesh / quality = total | cells remeshed | valid at T |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  const fluid::EnrightField u(unit(), 3.0);
  std::vector<int> resolutions = quick ? std::vector<int>{32} : std::vector<int>{64, 128};
  if (only) resolutions = {only};
  for (int res : resolutions) {
    const double h = 1.0 / res;
    tracker::SurfaceTracker tr(tracker::make_icosphere(Vec3(0.35, 0.35, 0.35), 0.15, h, tracker::kFirstLiquid),
                               std::nullopt, tracker_options(h));
    const double v0 = volume(tr.mesh());
    const int steps = 300;
    int tris[5] = {tr.mesh().triangle_count(), 0, 0, 0, 0};
    double v_half = 0, a_half = 0;
    Run run;
    for (int i = 0; i < steps; ++i) {
      step(tr, u, i * 0.01, 0.01, i, every, run);
      const int done = i + 1;
      if (done % 75 == 0) tris[done / 75] = tr.mesh().triangle_count();
      if (done == steps / 2) {
        v_half = volume(tr.mesh());
        a_half = area(tr.mesh());
        write_preview(tr.mesh(), "out/bench/enright_mesh_" + std::to_string(res) + "_half.png", Vec3(0.5, 0.6, 2.6), Vec3(0.5, 0.5, 0.5));
        write_preview(tr.mesh(), "out/bench/enright_mesh_" + std::to_string(res) + "_half_side.png", Vec3(2.6, 0.6, 0.5), Vec3(0.5, 0.5, 0.5));
        // The camera of bench/rls_scenarios, for the pure-RLS run beside it.
        write_preview(tr.mesh(), "out/bench/enright_mesh_" + std::to_string(res) + "_half_oblique.png", Vec3(1.9, 1.4, 2.3), Vec3(0.5, 0.5, 0.5));
      }
      if (done == 1) write_preview(tr.mesh(), "out/bench/enright_mesh_" + std::to_string(res) + "_start.png", Vec3(0.5, 0.6, 2.6), Vec3(0.5, 0.5, 0.5));
    }
    write_preview(tr.mesh(), "out/bench/enright_mesh_" + std::to_string(res) + "_end.png", Vec3(0.5, 0.6, 2.6), Vec3(0.5, 0.5, 0.5));
    const auto rep = tracker::validate(tr.mesh());
    const double total = run.advect + run.voxelize + run.cell_test + run.remesh + run.quality;
    const tracker::StageVolumes& dv = run.volume;
    std::printf("| %d^3 | %+.3f | %+.3f | %+.3f / %+.3f / %+.3f / %+.3f | %.2f | %d / %d / %d / %d / %d | %.4f / %.4f / %.4f / %.4f / %.4f = %.4f | %.4f%% in %d of %d passes | %s |\n",
                res, 100 * (v_half / v0 - 1), 100 * (volume(tr.mesh()) / v0 - 1), 100 * dv.advection / v0,
                100 * dv.topology / v0, 100 * dv.quality / v0, 100 * dv.cleanup / v0, 2 * v_half / a_half / h, tris[0], tris[1],
                tris[2], tris[3], tris[4], run.advect / steps, run.voxelize / steps, run.cell_test / steps,
                run.remesh / steps, run.quality / steps, total / steps, 100 * run.fraction(), run.events, run.passes,
                rep.ok() ? "yes" : rep.first_defect().c_str());
    std::fflush(stdout);
  }
}

// Zalesak: slotted sphere r 0.15 at (0.5, 0.75, 0.5), slot 0.05 wide and 0.125 deep from the
// bottom, rigid rotation about z through (0.5, 0.5), one turn; the mesh is contoured from the
// signed distance at edge h (so its slot edges are as sharp as the contouring makes them).
void zalesak(bool quick, int only, int every) {
  std::printf("\nZalesak's slotted sphere, full mesh tracker (topology every %d step(s), quality every step), one revolution, CFL 1\n", every);
  std::printf("| res | steps | volume after 1 rev %% | largest distance to the analytic shape (h) | s/step total | cells remeshed |\n");
  std::printf("|---|---|---|---|---|---|\n");
  const auto sdf = [](const Vec3& x) {
    const double s = (x - Vec3(0.5, 0.75, 0.5)).norm() - 0.15;
    const double slot = std::max(std::abs(x.x() - 0.5) - 0.025, x.y() - (0.6 + 0.125));
    return std::max(s, -slot);
  };
  const fluid::RotationField u(Vec3(0.5, 0.5, 0.5), Vec3(0, 0, 1), 1.0);
  std::vector<int> resolutions = quick ? std::vector<int>{50} : std::vector<int>{100, 160};
  if (only) resolutions = {only};
  for (int res : resolutions) {
    const double h = 1.0 / res;
    tracker::RegionalLevelSet shape(unit(), h);
    shape.initialize({{shape.add_region(tracker::kFirstLiquid), sdf}});
    tracker::SurfaceMesh mesh;
    mesh.append(tracker::contour_regions(shape).at(0).mesh);
    tracker::SurfaceTracker tr(std::move(mesh), std::nullopt, tracker_options(h));
    const double v0 = volume(tr.mesh());
    const int steps = static_cast<int>(std::ceil(2 * std::numbers::pi * 0.4 / h));
    const double dt = 1.0 / steps;
    Run run;
    for (int i = 0; i < steps; ++i) step(tr, u, i * dt, dt, i, every, run);
    double worst = 0;
    for (const Vec3& p : tr.mesh().positions()) worst = std::max(worst, std::abs(sdf(p)));
    const double total = run.advect + run.voxelize + run.cell_test + run.remesh + run.quality;
    std::printf("| %d^3 | %d | %+.3f | %.2f | %.4f | %.4f%% |\n", res, steps, 100 * (volume(tr.mesh()) / v0 - 1), worst / h,
                total / steps, 100 * run.fraction());
    std::fflush(stdout);
    write_preview(tr.mesh(), "out/bench/zalesak_mesh_" + std::to_string(res) + ".png", Vec3(0.5, 0.75, 1.4), Vec3(0.5, 0.72, 0.5));
  }
}

// Overlap volume between materials: finest-level nodes of a grid of spacing h, refined near S,
// where two materials' meshes both claim the point (intra-intersecting states), times h^3.
double overlap_volume(const tracker::SurfaceMesh& mesh, double h) {
  tracker::Srg grid(unit(), h);
  std::vector<std::uint8_t> levels = tracker::mesh_band_levels(mesh, grid, 2.0, {});
  for (auto& l : levels) l = l ? tracker::Srg::kFinest : 0;
  grid.refine(levels);
  const tracker::Voxelization vox = tracker::voxelize(mesh, grid);
  int n = 0;
  for (const auto& s : vox.states[tracker::Srg::kFinest]) n += s.kind == tracker::NodeState::Kind::intra_intersecting;
  return n * h * h * h;
}

// Three touching spheres of different materials through the Enright flow: per-material volume
// change and the overlap between materials after the topology passes.
void enright3(bool quick, int only, int every) {
  const int res = only ? only : quick ? 32 : 64;
  const double h = 1.0 / res;
  std::printf("\nThree-material Enright (touching spheres r 0.08 around (0.35, 0.35, 0.35)), %d^3, T = 3, dt = 0.01, topology every %d step(s)\n", res, every);
  tracker::SurfaceMesh mesh;
  for (int m = 0; m < 3; ++m) {
    const double a = 2 * std::numbers::pi * m / 3;
    mesh.append(tracker::make_icosphere(Vec3(0.35 + 0.09 * std::cos(a), 0.35 + 0.09 * std::sin(a), 0.35), 0.08, h,
                                        tracker::kFirstLiquid + m));
  }
  const fluid::EnrightField u(unit(), 3.0);
  tracker::SurfaceTracker tr(std::move(mesh), std::nullopt, tracker_options(h));
  const auto volumes = [&] {  // mesh and particles (what passes erased past shed_erased is droplets)
    std::vector<double> v(3, 0.0);
    for (const auto& [m, vol] : tr.liquid_volumes()) v[m - tracker::kFirstLiquid] = vol;
    return v;
  };
  const std::vector<double> v0 = volumes();
  const double fine = h / 2;
  std::printf("| t | volume change per material (mesh and particles) %% | particles | overlap (h^3, measured at h/2) | triangles | valid |\n|---|---|---|---|---|---|\n");
  double worst_overlap = 0;
  Run run;
  for (int i = 0; i < 300; ++i) {
    step(tr, u, i * 0.01, 0.01, i, every, run);
    if ((i + 1) % every == 0) worst_overlap = std::max(worst_overlap, overlap_volume(tr.mesh(), fine) / (h * h * h));
    if ((i + 1) % 30 == 0) {
      const double ov = overlap_volume(tr.mesh(), fine) / (h * h * h);
      const std::vector<double> v = volumes();
      const auto rep = tracker::validate(tr.mesh());
      std::printf("| %.1f | %+.3f / %+.3f / %+.3f | %zu | %.2f | %d | %s |\n", (i + 1) * 0.01, 100 * (v[0] / v0[0] - 1),
                  100 * (v[1] / v0[1] - 1), 100 * (v[2] / v0[2] - 1), tr.particles().size(), ov, tr.mesh().triangle_count(),
                  rep.ok() ? "yes" : "no");
      std::fflush(stdout);
    }
  }
  std::printf("largest overlap after any pass %.2f h^3 (one fine node stands for 0.125 h^3); cells remeshed %.4f%%, %d events in %d passes\n",
              worst_overlap, 100 * run.fraction(), run.events, run.passes);
  std::vector<double> in_particles(3, 0.0);
  for (const tracker::Particle& p : tr.particles()) in_particles[p.material - tracker::kFirstLiquid] += tracker::particle_volume(p);
  std::printf("held by particles at T: %.2f / %.2f / %.2f %% of each material\n", 100 * in_particles[0] / v0[0],
              100 * in_particles[1] / v0[1], 100 * in_particles[2] / v0[2]);
  std::printf("s/step: advect %.4f, voxelize %.4f, cell test %.4f, remesh %.4f, quality %.4f (the overlap measure not counted)\n",
              run.advect / 300, run.voxelize / 300, run.cell_test / 300, run.remesh / 300, run.quality / 300);
  write_preview(tr.mesh(), "out/bench/enright3_end.png", Vec3(0.5, 0.6, 2.6), Vec3(0.5, 0.5, 0.5));
}

// Topology pass cost on a multi-material curl-noise run: seeded sphere packings of five
// materials, one pass per step.
void curl(bool quick, int only, int every) {
  const int res = only ? only : quick ? 32 : 64;
  const double h = 1.0 / res;
  fluid::CurlNoiseOptions noise;
  noise.amplitude = 0.3;
  const fluid::CurlNoiseField u(unit(), noise);
  tracker::SurfaceMesh mesh;
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) {
        const Vec3 c(0.25 + 0.25 * i, 0.25 + 0.25 * j, 0.25 + 0.25 * k);
        mesh.append(tracker::make_icosphere(c, 0.1, h, tracker::kFirstLiquid + (n++ % 5)));
      }
    }
  }
  std::printf("\nCurl noise, 27 spheres r 0.1 of 5 materials 0.05 apart, %d^3, dt = 0.01, %d steps, topology every %d step(s)\n", res, quick ? 40 : 100, every);
  tracker::SurfaceTracker tr(std::move(mesh), std::nullopt, tracker_options(h));
  Run run;
  const int steps = quick ? 40 : 100;
  std::printf("| step | triangles | cells remeshed so far |\n|---|---|---|\n");
  for (int i = 0; i < steps; ++i) {
    step(tr, u, i * 0.01, 0.01, i, every, run);
    if ((i + 1) % 20 == 0) {
      std::printf("| %d | %d | %.3f%% |\n", i + 1, tr.mesh().triangle_count(), 100 * run.fraction());
      std::fflush(stdout);
    }
  }
  const auto rep = tracker::validate(tr.mesh());
  std::printf("| triangles at end | s/pass: voxelize / cell test / remesh | cells remeshed (of tested) | passes with events | holes filled | reverted | valid |\n|---|---|---|---|---|---|---|\n");
  std::printf("| %d | %.4f / %.4f / %.4f | %.3f%% | %d of %d | %d | %d | %s |\n", tr.mesh().triangle_count(),
              run.voxelize / run.passes, run.cell_test / run.passes, run.remesh / run.passes, 100 * run.fraction(),
              run.events, run.passes, run.holes, run.reverted, rep.ok() ? "yes" : rep.first_defect().c_str());
  write_preview(tr.mesh(), "out/bench/curl_topology_end.png", Vec3(0.5, 0.6, 2.6), Vec3(0.5, 0.5, 0.5));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "all";
  bool quick = false;
  int only = 0, every = 1, threads = 0;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      quick = true;
    } else if (a == "--res" && i + 1 < argc) {
      only = std::atoi(argv[++i]);
    } else if (a == "--every" && i + 1 < argc) {
      every = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--shed" && i + 1 < argc) {
      g_shed_erased = std::atof(argv[++i]);
    } else if (a == "--no-necks") {
      g_split_necks = false;
    } else if (a == "--no-tangled") {
      g_tangled_on_h = false;
    } else if (a == "--threads" && i + 1 < argc) {
      threads = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (what != "all" && what != "enright" && what != "zalesak" && what != "enright3" && what != "curl") {
    std::fprintf(stderr, "usage: mesh_scenarios [enright|zalesak|enright3|curl|all] [--quick | --res N] [--every N] [--threads N] [--no-necks] [--no-tangled] [--shed F]\n");
    return 2;
  }
  std::optional<tbb::global_control> limit;
  if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
  std::printf("threads: %s\n", threads > 0 ? std::to_string(threads).c_str() : "all");
  std::filesystem::create_directories("out/bench");
  if (what == "all" || what == "enright") enright(quick, only, every);
  if (what == "all" || what == "zalesak") zalesak(quick, only, every);
  if (what == "all" || what == "enright3") enright3(quick, only, every);
  if (what == "all" || what == "curl") curl(quick, only, every);
  return 0;
}
