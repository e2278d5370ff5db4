// Renderer figures: path tracer rays/s against raw rtcIntersect1 throughput on the same
// scene in the same run, samples/s at 1280x720, BVH build time against triangle count, and
// preview milliseconds per frame at 100k and 1M triangles.
//   build/bench/render_bench [scene.json]   (default scenes/cocktail_glass.json)
#include <embree3/rtcore.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <thread>

#include "pipeline/initial_surfaces.hpp"
#include "pipeline/render_bridge.hpp"
#include "pipeline/scene_parse.hpp"
#include "render/path_tracer.hpp"
#include "render/preview.hpp"
#include "tracker/primitive_meshes.hpp"

namespace {

using namespace meniscus;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Raw Embree: the same triangles and the camera's jittered primary rays, traced one by one on
// one thread (the path tracer's rays include incoherent secondary ones, so this is the
// favourable case for raw Embree).
double raw_rays_per_second(const render::RenderScene& scene, std::uint64_t count) {
  RTCDevice device = rtcNewDevice(nullptr);
  RTCScene bvh = rtcNewScene(device);
  render::Vec3f lo = render::Vec3f::Constant(1e30f), hi = render::Vec3f::Constant(-1e30f);
  for (const auto& m : scene.meshes) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, m.positions.size()));
    for (size_t i = 0; i < m.positions.size(); ++i) {
      for (int k = 0; k < 3; ++k) v[3 * i + k] = m.positions[i][k];
      lo = lo.cwiseMin(m.positions[i]), hi = hi.cwiseMax(m.positions[i]);
    }
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, m.triangles.size()));
    for (size_t t = 0; t < m.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) idx[3 * t + k] = m.triangles[t][k];
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(bvh, g);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(bvh);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<std::array<float, 6>> rays(count);
  const render::Camera& c = scene.camera;
  const render::Vec3f f = (c.look_at - c.position).normalized(), sx = f.cross(c.up).normalized(), sy = sx.cross(f);
  const float t = std::tan(0.5f * c.fov_deg * 3.14159265f / 180.0f);
  for (size_t i = 0; i < rays.size(); ++i) {
    const float px = (2 * ((i % 1280) + u(rng)) / 1280 - 1) * t * 16 / 9, py = (1 - 2 * ((i / 1280 % 720) + u(rng)) / 720) * t;
    const render::Vec3f d = (f + px * sx + py * sy).normalized();
    rays[i] = {c.position.x(), c.position.y(), c.position.z(), d.x(), d.y(), d.z()};
  }
  const auto t0 = Clock::now();
  unsigned hits = 0;
  for (const auto& r : rays) {  // single thread: compare with the path tracer's per-thread rate
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh{};
    rh.ray.org_x = r[0], rh.ray.org_y = r[1], rh.ray.org_z = r[2];
    rh.ray.dir_x = r[3], rh.ray.dir_y = r[4], rh.ray.dir_z = r[5];
    rh.ray.tfar = 1e30f;
    rh.ray.mask = ~0u;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(bvh, &ctx, &rh);
    hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  }
  const double s = since(t0);
  std::printf("  raw rtcIntersect1: %llu rays (%u hits) in %.3f s\n", (unsigned long long)count, hits, s);
  rtcReleaseScene(bvh);
  rtcReleaseDevice(device);
  return count / s;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : "scenes/cocktail_glass.json";
  const pipeline::SceneDesc desc = pipeline::load_scene(file);
  const pipeline::InitialSurfaces init = pipeline::build_initial_surfaces(desc);
  tracker::SurfaceTracker tracker(init.liquids);
  const render::RenderScene scene = pipeline::to_render_scene(desc, tracker.extract(), init.solids);
  size_t triangles = 0;
  for (const auto& m : scene.meshes) triangles += m.triangles.size();
  std::printf("%s: %zu meshes, %zu triangles\n", file.c_str(), scene.meshes.size(), triangles);

  // Path tracer at 1280x720, 4 spp, one thread per core as TBB likes; rays counted by the tracer.
  render::PathTracerOptions o{1280, 720, 4, 48, 1, 1};
  const render::PathTracer pt(scene, o);
  const auto t0 = Clock::now();
  const render::RadianceImage img = pt.render();
  const double s = since(t0);
  const unsigned cores = std::thread::hardware_concurrency();
  const double pt_rays = img.rays / s;
  std::printf("path tracer 1280x720 x %d spp: %.2f s, %.0f samples/s, %.2f M rays/s on %u threads (%.2f M rays/s per thread)\n",
              o.spp, s, 1280.0 * 720 * o.spp / s, pt_rays / 1e6, cores, pt_rays / cores / 1e6);
  const double raw = raw_rays_per_second(scene, 1280 * 720 * 2);
  std::printf("  raw: %.2f M rays/s on 1 thread; path tracer per thread / raw = %.2f\n", raw / 1e6, pt_rays / cores / raw);

  std::printf("BVH build (PathTracer construction) against triangles:\n");
  // Level-5 to level-7 icospheres, and four level-7 ones for 1.3M triangles.
  for (auto [edge, copies] : {std::pair{0.05, 1}, {0.02, 1}, {0.01, 1}, {0.005, 1}, {0.005, 4}}) {
    render::RenderScene s2;
    s2.materials = {{}};
    render::RenderMesh rm;
    for (int k = 0; k < copies; ++k) {
      const auto mesh = tracker::make_icosphere({2.5 * k, 0, 0}, 1.0, edge, tracker::kFirstLiquid).material_mesh(tracker::kFirstLiquid);
      const auto base = static_cast<std::uint32_t>(rm.positions.size());
      for (const auto& p : mesh.positions) rm.positions.push_back(p.cast<float>());
      for (const auto& t : mesh.triangles) rm.triangles.push_back({base + t[0], base + t[1], base + t[2]});
    }
    s2.meshes = {rm};
    const auto b0 = Clock::now();
    const render::PathTracer built(s2, {16, 16, 1, 1, 1, 1});
    const double bs = since(b0);
    std::printf("  %8zu triangles: %7.1f ms (%.0f ns/triangle)\n", rm.triangles.size(), 1e3 * bs, 1e9 * bs / rm.triangles.size());
    if (rm.triangles.size() > 80000) {
      render::Preview preview({1280, 720, 4, false});
      s2.camera.position = {3.75f, 1.5f, 9}, s2.camera.look_at = {3.75f, 0, 0};
      preview.render(s2);  // warm up
      const auto p0 = Clock::now();
      for (int i = 0; i < 3; ++i) preview.render(s2);
      std::printf("  preview 1280x720 of %zu triangles: %.1f ms per frame\n", rm.triangles.size(), 1e3 * since(p0) / 3);
    }
  }
  return 0;
}
