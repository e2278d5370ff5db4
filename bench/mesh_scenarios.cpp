// Mesh-tracker scenario runs (paper §7 quality operations on the explicit S, issue "mesh quality
// and the standard tracking benchmarks"): the Enright deformation test and Zalesak's slotted
// sphere with RK3 vertex advection and the quality pass after every step. The topology pass
// (§5-§6) is not part of these runs yet. Prints volume change, triangle counts, time per step by
// stage, and writes previews to out/bench/.
//   build/bench/mesh_scenarios [enright|zalesak|enright3|all] [--quick | --res N]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "bench/bench_preview.hpp"
#include "render/preview.hpp"
#include "tracker/advect_mesh.hpp"
#include "tracker/fluid/analytic_fields.hpp"
#include "tracker/mesh_quality.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/regional_level_set.hpp"
#include "tracker/rls_contour.hpp"
#include "tracker/stopwatch.hpp"
#include "tracker/voxelize.hpp"

namespace {

using namespace meniscus;
using tracker::Vec3;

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

tracker::Aabb unit() {
  tracker::Aabb b;
  b.extend(Vec3::Zero());
  b.extend(Vec3::Ones());
  return b;
}

// Enright: sphere r 0.15 at (0.35, 0.35, 0.35), T = 3, 300 RK3 steps of 0.01.
void enright(bool quick, int only) {
  std::printf("\nEnright deformation, mesh tracker (RK3 + quality pass every step, no topology pass), T = 3, dt = 0.01\n");
  std::printf("| res | edges (h) | V(T/2) %% | V(T) %% | mean thickness 2V/A at T/2 (h) | triangles 0 / T/4 / T/2 / 3T/4 / T | advect s/step | quality s/step | valid at T |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  const fluid::EnrightField u(unit(), 3.0);
  std::vector<int> resolutions = quick ? std::vector<int>{32} : std::vector<int>{64, 128};
  if (only) resolutions = {only};
  for (int res : resolutions) {
    const double h = 1.0 / res;
    tracker::SurfaceMesh mesh = tracker::make_icosphere(Vec3(0.35, 0.35, 0.35), 0.15, h, tracker::kFirstLiquid);
    tracker::MeshQualityOptions q;
    q.h = h;
    q.passes = 1;
    const double v0 = volume(mesh);
    const int steps = 300;
    int tris[5] = {mesh.triangle_count(), 0, 0, 0, 0};
    double v_half = 0, a_half = 0, s_adv = 0, s_q = 0;
    for (int i = 0; i < steps; ++i) {
      tracker::Stopwatch watch;
      tracker::advect_mesh(mesh, u, i * 0.01, 0.01);
      s_adv += watch.lap();
      tracker::improve_mesh_quality(mesh, q);
      s_q += watch.lap();
      const int done = i + 1;
      if (done % 75 == 0) tris[done / 75] = mesh.triangle_count();
      if (done == steps / 2) {
        v_half = volume(mesh);
        a_half = area(mesh);
        write_preview(mesh, "out/bench/enright_mesh_" + std::to_string(res) + "_half.png", Vec3(0.5, 0.6, 2.6), Vec3(0.5, 0.5, 0.5));
        write_preview(mesh, "out/bench/enright_mesh_" + std::to_string(res) + "_half_side.png", Vec3(2.6, 0.6, 0.5), Vec3(0.5, 0.5, 0.5));
      }
    }
    write_preview(mesh, "out/bench/enright_mesh_" + std::to_string(res) + "_end.png", Vec3(0.5, 0.6, 2.6), Vec3(0.5, 0.5, 0.5));
    const auto rep = tracker::validate(mesh);
    std::printf("| %d^3 | %.1f-%.1f | %+.3f | %+.3f | %.2f | %d / %d / %d / %d / %d | %.4f | %.4f | %s |\n", res, q.min_edge,
                q.max_edge, 100 * (v_half / v0 - 1), 100 * (volume(mesh) / v0 - 1), 2 * v_half / a_half / h, tris[0], tris[1], tris[2], tris[3],
                tris[4], s_adv / steps, s_q / steps, rep.ok() ? "yes" : rep.first_defect().c_str());
    std::fflush(stdout);
  }
}

// Zalesak: slotted sphere r 0.15 at (0.5, 0.75, 0.5), slot 0.05 wide and 0.125 deep from the
// bottom, rigid rotation about z through (0.5, 0.5), one turn; the mesh is contoured from the
// signed distance at edge h (so its slot edges are as sharp as the contouring makes them).
void zalesak(bool quick, int only) {
  std::printf("\nZalesak's slotted sphere, mesh tracker (RK3 + quality pass every step), one revolution, CFL 1\n");
  std::printf("| res | steps | volume after 1 rev %% | largest distance to the analytic shape (h) | quality s/step |\n");
  std::printf("|---|---|---|---|---|\n");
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
    tracker::MeshQualityOptions q;
    q.h = h;
    q.passes = 1;
    const double v0 = volume(mesh);
    const int steps = static_cast<int>(std::ceil(2 * std::numbers::pi * 0.4 / h));
    const double dt = 1.0 / steps;
    double s_q = 0;
    for (int i = 0; i < steps; ++i) {
      tracker::advect_mesh(mesh, u, i * dt, dt);
      tracker::Stopwatch watch;
      tracker::improve_mesh_quality(mesh, q);
      s_q += watch.lap();
    }
    double worst = 0;
    for (const Vec3& p : mesh.positions()) worst = std::max(worst, std::abs(sdf(p)));
    std::printf("| %d^3 | %d | %+.3f | %.2f | %.4f |\n", res, steps, 100 * (volume(mesh) / v0 - 1), worst / h, s_q / steps);
    std::fflush(stdout);
    write_preview(mesh, "out/bench/zalesak_mesh_" + std::to_string(res) + ".png", Vec3(0.5, 0.75, 1.4), Vec3(0.5, 0.72, 0.5));
  }
}

// Overlap volume between materials: finest-level nodes of a fully refined grid of spacing h
// where two materials' meshes both claim the point (intra-intersecting states), times h^3.
double overlap_volume(const tracker::SurfaceMesh& mesh, double h) {
  tracker::Srg grid(unit(), h);
  grid.refine(std::vector<std::uint8_t>(grid.cell_count(), tracker::Srg::kFinest));
  const tracker::Voxelization vox = tracker::voxelize(mesh, grid);
  int n = 0;
  for (const auto& s : vox.states[tracker::Srg::kFinest]) n += s.kind == tracker::NodeState::Kind::intra_intersecting;
  return n * h * h * h;
}

// Three materials in touching cubes side by side along x (the shared faces are coincident
// copies), through the Enright flow: per-material volume change and overlap after the passes.
void enright3(bool quick, int only) {
  const int res = only ? only : quick ? 32 : 64;
  const double h = 1.0 / res;
  std::printf("\nThree-material Enright (touching cubes of 0.1 at x = 0.2 / 0.3 / 0.4, y, z from 0.3), %d^3, T = 3, dt = 0.01\n", res);
  tracker::SurfaceMesh mesh;
  for (int m = 0; m < 3; ++m) {
    mesh.append(tracker::make_box(Vec3(0.2 + 0.1 * m, 0.3, 0.3), Vec3(0.3 + 0.1 * m, 0.4, 0.4), h, tracker::kFirstLiquid + m));
  }
  const fluid::EnrightField u(unit(), 3.0);
  tracker::MeshQualityOptions q;
  q.h = h;
  q.passes = 1;
  const auto volumes = [&] {
    std::vector<double> v;
    for (const auto& r : tracker::validate(mesh).materials) v.push_back(r.volume);
    return v;
  };
  const std::vector<double> v0 = volumes();
  const double fine = h / 2;
  std::printf("| t | volume change per material %% | overlap (h^3, measured at h/2) | triangles | valid |\n|---|---|---|---|---|\n");
  double worst_overlap = 0;
  for (int i = 0; i < 300; ++i) {
    tracker::advect_mesh(mesh, u, i * 0.01, 0.01);
    tracker::improve_mesh_quality(mesh, q);
    if ((i + 1) % 30 == 0) {
      const double ov = overlap_volume(mesh, fine) / (h * h * h);
      worst_overlap = std::max(worst_overlap, ov);
      const std::vector<double> v = volumes();
      const auto rep = tracker::validate(mesh);
      std::printf("| %.1f | %+.3f / %+.3f / %+.3f | %.2f | %d | %s |\n", (i + 1) * 0.01, 100 * (v[0] / v0[0] - 1),
                  100 * (v[1] / v0[1] - 1), 100 * (v[2] / v0[2] - 1), ov, mesh.triangle_count(), rep.ok() ? "yes" : "no");
      std::fflush(stdout);
    }
  }
  std::printf("largest overlap %.2f h^3 (a sheet of one fine node has about 0.125 h^3 per node)\n", worst_overlap);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "all";
  const bool quick = argc > 2 && std::string(argv[2]) == "--quick";
  const int only = argc > 3 && std::string(argv[2]) == "--res" ? std::atoi(argv[3]) : 0;
  if (what != "all" && what != "enright" && what != "zalesak" && what != "enright3") {
    std::fprintf(stderr, "usage: mesh_scenarios [enright|zalesak|enright3|all] [--quick | --res N]\n");
    return 2;
  }
  if (what == "all" || what == "enright") enright(quick, only);
  if (what == "all" || what == "zalesak") zalesak(quick, only);
  if (what == "all" || what == "enright3") enright3(quick, only);
  return 0;
}
