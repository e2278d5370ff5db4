// RLS scenario runs (paper §4, Fig. 2): Zalesak's slotted sphere and the Enright deformation
// test on the SRG with SL-linear, SL-cubic and BFECC; a three-region variant; memory against a
// dense grid; time per step and per band node against resolution. Prints one table each and
// writes preview images to out/bench/.
//   build/bench/rls_scenarios [zalesak|enright|regions|scaling|all] [--quick | --res N]
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include "bench/bench_preview.hpp"
#include "render/preview.hpp"
#include "tracker/advect_rls.hpp"
#include "tracker/fluid/analytic_fields.hpp"
#include "tracker/redistance_rls.hpp"
#include "tracker/rls_contour.hpp"
#include "tracker/winding_number.hpp"

namespace {

using namespace meniscus;
using tracker::RlsScheme;

const char* name(RlsScheme s) {
  return s == RlsScheme::sl_linear ? "SL-linear" : s == RlsScheme::sl_cubic ? "SL-cubic" : "BFECC";
}

Aabb box(double lo, double hi) {
  Aabb b;
  b.extend(Vec3::Constant(lo));
  b.extend(Vec3::Constant(hi));
  return b;
}

double volume(const tracker::RegionalLevelSet& rls, int code) {
  for (const auto& r : tracker::contour_regions(rls)) {
    if (r.code == code) return tracker::enclosed_volume(r.mesh.positions, r.mesh.triangles);
  }
  return 0.0;
}

int band_nodes(const tracker::RegionalLevelSet& rls) { return rls.grid().node_count(tracker::Srg::kFinest); }

void write_preview(const tracker::RegionalLevelSet& rls, const std::string& file, const Vec3& eye, const Vec3& at) {
  render::RenderScene scene;
  const render::Vec3f colors[] = {{0.9f, 0.3f, 0.2f}, {0.2f, 0.5f, 0.9f}, {0.95f, 0.8f, 0.2f}, {0.3f, 0.8f, 0.4f}};
  for (const auto& r : tracker::contour_regions(rls)) {
    render::RenderMesh m;
    m.material = static_cast<int>(scene.materials.size());
    std::string name = "r";  // not "r" + to_string(): g++ 12 warns falsely there (-Wrestrict, GCC PR 105651)
    name += std::to_string(r.code);
    scene.materials.push_back({name, colors[(r.code - 1) % 4], 1.0f, 1.33f});
    for (const auto& p : r.mesh.positions) m.positions.push_back(p.cast<float>());
    for (const auto& t : r.mesh.triangles) m.triangles.push_back({std::uint32_t(t[0]), std::uint32_t(t[1]), std::uint32_t(t[2])});
    scene.meshes.push_back(std::move(m));
  }
  bench::write_preview_png(std::move(scene), file, eye, at);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Zalesak (Enright et al. 2002): 100^3 domain, sphere r = 15 at (50, 75, 50), slot of width 5
// cut from the bottom of the sphere up to a depth of 12.5 (through the whole sphere in z),
// rigid rotation about the z axis through (50, 50), one turn in 628 time units.
void zalesak(bool quick) {
  std::printf("\nZalesak's slotted sphere, one revolution (628 time units), CFL 1 at the sphere's speed\n");
  std::printf("%-10s %-10s %8s %10s %12s %12s %10s %10s\n", "resolution", "scheme", "steps", "volume %", "band nodes",
              "SRG MB", "dense MB", "dense/SRG");
  auto sdf = [](const Vec3& x) {
    const double s = (x - Vec3(50, 75, 50)).norm() - 15.0;
    const double slot = std::max(std::abs(x.x() - 50) - 2.5, x.y() - (60.0 + 12.5));
    return std::max(s, -slot);
  };
  const fluid::RotationField u(Vec3(50, 50, 50), Vec3(0, 0, 1), 628.0);
  for (int res : quick ? std::vector<int>{100} : std::vector<int>{100, 160}) {
    for (RlsScheme scheme : {RlsScheme::sl_linear, RlsScheme::sl_cubic, RlsScheme::bfecc}) {
      const double h = 100.0 / res;
      tracker::RegionalLevelSet rls(box(0, 100), h);
      const int k = rls.add_region(tracker::kFirstLiquid);
      rls.initialize({{k, sdf}});
      const double v0 = volume(rls, k);
      // Fastest point of the sphere moves at omega * 40; one h per step.
      const int steps = static_cast<int>(std::ceil(628.0 * (2 * std::numbers::pi / 628.0 * 40.0) / h));
      const double dt = 628.0 / steps;
      size_t peak = 0;
      for (int i = 0; i < steps; ++i) {
        tracker::advect_rls(rls, u, i * dt, dt, {scheme});
        peak = std::max(peak, rls.memory_bytes());
      }
      const double v1 = volume(rls, k);
      const double dense = std::pow(res + 1.0, 3) * sizeof(tracker::RlsValue) / 1048576.0;
      std::printf("%-10d %-10s %8d %10.2f %12d %12.1f %10.1f %10.1f\n", res, name(scheme), steps, 100.0 * v1 / v0,
                  band_nodes(rls), peak / 1048576.0, dense, dense * 1048576.0 / peak);
      std::fflush(stdout);
      write_preview(rls, "out/bench/zalesak_" + std::to_string(res) + "_" + name(scheme) + ".png",
                    Vec3(50, 75, 140), Vec3(50, 72, 50));
    }
  }
}

// Enright et al. 2002: sphere r = 0.15 at (0.35, 0.35, 0.35) in the unit cube, T = 3.
void enright(bool quick, int only_res) {
  std::printf("\nEnright deformation (T = 3), BFECC, CFL 1 at the field's peak speed; redistancing off, or every\n"
              "T/30 (once per frame of scenes/enright_rls.json)\n");
  std::printf("%-10s %-9s %8s %12s %12s %12s %12s %10s %10s\n", "resolution", "redist", "steps", "vol% T/2",
              "vol% T", "band nodes", "SRG MB peak", "dense MB", "s/step");
  const fluid::EnrightField u(box(0, 1), 3.0);
  for (int res : quick ? std::vector<int>{64} : std::vector<int>{64, 128})
  for (bool redist : {false, true}) {
    if (only_res && res != only_res) continue;
    const double h = 1.0 / res;
    tracker::RegionalLevelSet rls(box(0, 1), h);
    const int k = rls.add_region(tracker::kFirstLiquid);
    rls.initialize({{k, [](const Vec3& x) { return (x - Vec3(0.35, 0.35, 0.35)).norm() - 0.15; }}});
    const double v0 = volume(rls, k);
    const int steps = 2 * static_cast<int>(std::ceil(1.5 * 2.0 / h));  // |u| <= 2
    const double dt = 3.0 / steps;
    size_t peak = 0;
    double half = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const int every = std::max(1, steps / 30);
    const std::string tag = std::to_string(res) + (redist ? "_redist" : "");
    for (int i = 0; i < steps; ++i) {
      tracker::advect_rls(rls, u, i * dt, dt, {RlsScheme::bfecc});
      if (redist && (i + 1) % every == 0) tracker::redistance_rls(rls);
      peak = std::max(peak, rls.memory_bytes());
      if (i + 1 == steps / 2) {
        half = volume(rls, k);
        write_preview(rls, "out/bench/enright_rls_" + tag + "_half.png", Vec3(1.9, 1.4, 2.3), Vec3(0.5, 0.5, 0.5));
      }
    }
    const double secs = seconds_since(t0) / steps;
    const double dense = std::pow(res + 1.0, 3) * sizeof(tracker::RlsValue) / 1048576.0;
    std::printf("%-10d %-9s %8d %12.2f %12.2f %12d %12.1f %10.1f %10.3f\n", res, redist ? "yes" : "no", steps, 100 * half / v0,
                100 * volume(rls, k) / v0, band_nodes(rls), peak / 1048576.0, dense, secs);
    std::fflush(stdout);
    write_preview(rls, "out/bench/enright_rls_" + tag + "_end.png", Vec3(1.9, 1.4, 2.3), Vec3(0.5, 0.5, 0.5));
  }
}

// Three touching spheres of three regions in a curl-noise flow: per-region volume, and how
// many sample points two region meshes claim at once, or no mesh claims where the RLS says a
// region is.
void regions(bool quick) {
  std::printf("\nThree touching regions in curl noise (64^3, BFECC, 48 steps of 1/48 s)\n");
  tracker::RegionalLevelSet rls(box(0, 1), 1.0 / 64);
  const int a = rls.add_region(2), b = rls.add_region(3), c = rls.add_region(4);
  auto ball = [](Vec3 o, double r) { return [o, r](const Vec3& x) { return (x - o).norm() - r; }; };
  rls.initialize({{a, ball({0.35, 0.5, 0.5}, 0.15)}, {b, ball({0.65, 0.5, 0.5}, 0.15)}, {c, ball({0.5, 0.74, 0.5}, 0.12)}});
  std::vector<double> v0;
  for (const auto& r : tracker::contour_regions(rls)) v0.push_back(tracker::enclosed_volume(r.mesh.positions, r.mesh.triangles));
  fluid::CurlNoiseOptions o;
  o.seed = 4, o.scale = 0.8, o.amplitude = 0.25;
  const fluid::CurlNoiseField u(box(0, 1), o);
  const int steps = quick ? 12 : 48;
  for (int i = 0; i < steps; ++i) tracker::advect_rls(rls, u, i / 48.0, 1 / 48.0, {RlsScheme::bfecc});
  const auto meshes = tracker::contour_regions(rls);
  std::printf("%-8s %12s %12s %10s\n", "region", "V start", "V end", "change %");
  for (size_t i = 0; i < meshes.size(); ++i) {
    const double v = tracker::enclosed_volume(meshes[i].mesh.positions, meshes[i].mesh.triangles);
    std::printf("%-8d %12.6f %12.6f %10.3f\n", meshes[i].code, v0[i], v, 100 * (v - v0[i]) / v0[i]);
  }
  // Every band node carries exactly one code by construction; check the contoured meshes too.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uni(0.15, 0.85);
  int claimed_twice = 0, unclaimed = 0, samples = quick ? 2000 : 20000;
  for (int s = 0; s < samples; ++s) {
    const Vec3 p(uni(rng), uni(rng), uni(rng));
    int inside = 0;
    for (const auto& m : meshes) inside += tracker::winding_number(m.mesh.positions, m.mesh.triangles, p) > 0.5;
    claimed_twice += inside > 1;
    unclaimed += inside == 0 && rls.sample(p).code > 0 && rls.sample(p).d > 1.0 / 64;
  }
  int nodes = 0, zero_or_two = 0;
  for (const auto& v : rls.values()[tracker::Srg::kFinest]) ++nodes, zero_or_two += v.code < 0;
  std::printf("band nodes %d, nodes with no or two codes %d (%.4f%%)\n", nodes, zero_or_two, 100.0 * zero_or_two / nodes);
  std::printf("sample points inside two region meshes: %d of %d; inside a region but no mesh: %d\n", claimed_twice,
              samples, unclaimed);
  write_preview(rls, "out/bench/three_regions.png", Vec3(0.5, 0.7, 2.6), Vec3(0.5, 0.5, 0.5));
}

// Time per BFECC step of a sphere (r = 0.3) in a rigid rotation, against resolution.
void scaling(bool quick) {
  std::printf("\nBFECC step cost against resolution (sphere r = 0.3, rotation, 3 steps)\n");
  std::printf("%-10s %12s %12s %14s %12s %10s %12s\n", "resolution", "band nodes", "s/step", "ns/band node", "SRG MB",
              "dense MB", "dense/SRG");
  const fluid::RotationField u(Vec3(0.5, 0.5, 0.5), Vec3(0, 1, 0), 4.0);
  for (int res : quick ? std::vector<int>{64, 128} : std::vector<int>{64, 128, 256}) {
    tracker::RegionalLevelSet rls(box(0, 1), 1.0 / res);
    const int k = rls.add_region(tracker::kFirstLiquid);
    rls.initialize({{k, [](const Vec3& x) { return (x - Vec3(0.5, 0.5, 0.5)).norm() - 0.3; }}});
    tracker::advect_rls(rls, u, 0, 0.5 / res, {RlsScheme::bfecc});  // warm the band
    const auto t0 = std::chrono::steady_clock::now();
    const int steps = 3;
    for (int i = 0; i < steps; ++i) tracker::advect_rls(rls, u, (i + 1) * 0.5 / res, 0.5 / res, {RlsScheme::bfecc});
    const double s = seconds_since(t0) / steps;
    const double dense = std::pow(res + 1.0, 3) * sizeof(tracker::RlsValue);
    std::printf("%-10d %12d %12.3f %14.1f %12.1f %10.1f %12.1f\n", res, band_nodes(rls), s, 1e9 * s / band_nodes(rls),
                rls.memory_bytes() / 1048576.0, dense / 1048576.0, dense / rls.memory_bytes());
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "all";
  const bool quick = argc > 2 && std::string(argv[2]) == "--quick";
  const int only_res = argc > 3 && std::string(argv[2]) == "--res" ? std::atoi(argv[3]) : 0;
  if (what == "zalesak" || what == "all") zalesak(quick);
  if (what == "enright" || what == "all") enright(quick, only_res);
  if (what == "regions" || what == "all") regions(quick);
  if (what == "scaling" || what == "all") scaling(quick);
  return 0;
}
