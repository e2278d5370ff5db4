// The §7 quality pass (split, collapse, flip, smooth) on a jittered drop of oil in water, whose
// contact is a twin interface, with the thread count as the argument: the edge operations run
// tile by tile in parallel (tracker/quality_tiles), smoothing per vertex.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <map>
#include <random>

#include "tracker/mesh_quality.hpp"
#include "tracker/primitive_meshes.hpp"

namespace meniscus::tracker {
namespace {

SurfaceMesh jittered_drop_in_water(double h) {
  SurfaceMesh m = make_box(Vec3(0.1, 0.1, 0.1), Vec3(0.9, 0.9, 0.9), h, kFirstLiquid);
  const SurfaceMesh drop = make_icosphere(Vec3(0.5, 0.5, 0.5), 0.3, h, kFirstLiquid + 1);
  m.append(drop, true, kFirstLiquid);
  m.append(drop);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1, 1);
  std::map<std::array<double, 3>, Vec3> moved;  // twins move together
  for (Vec3& x : m.mutable_positions()) {
    auto [it, fresh] = moved.try_emplace({x.x(), x.y(), x.z()}, Vec3::Zero());
    if (fresh) it->second = 0.3 * h * Vec3(uni(rng), uni(rng), uni(rng));
    x += it->second;
  }
  return m;
}

// Argument 0: one sweep in candidate order (the baseline); 1 and 2: tiles, on that many threads.
void BM_QualityThreads(benchmark::State& state) {
  const int threads = std::max(1, static_cast<int>(state.range(0)));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  const double h = 0.005;
  const SurfaceMesh mesh = jittered_drop_in_water(h);
  MeshQualityOptions o;
  o.h = h;
  o.tiles = state.range(0) > 0;
  MeshQualityStats st;
  for (auto _ : state) benchmark::DoNotOptimize(improved_mesh_quality(mesh, o, st));
  state.counters["threads"] = threads;
  state.counters["tiles"] = o.tiles;
  state.counters["triangles"] = mesh.triangle_count();
  state.counters["collapses"] = st.collapses;
  state.counters["flips"] = st.flips;
}
BENCHMARK(BM_QualityThreads)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace meniscus::tracker
