// Voxelization by grid scanning (§5.1): time against triangle count at a fixed grid (expect
// linear), against the number of materials at a fixed triangle count (expect flat), and with
// 1 and 2 threads (lines are scanned in parallel).
//   build/bench/bench_voxelize
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "tracker/mesh_distance.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/voxelize.hpp"

namespace {

using namespace meniscus;
using namespace meniscus::tracker;

Srg grid_for(const SurfaceMesh& mesh) {
  Aabb b;
  b.extend(Vec3::Zero());
  b.extend(Vec3::Ones());
  Srg g(b, 1.0 / 128);
  g.refine(mesh_band_levels(mesh, g, 3.0, {}));
  return g;
}

void BM_VoxelizeTriangles(benchmark::State& state) {
  const SurfaceMesh mesh = make_icosphere({0.5, 0.5, 0.5}, 0.3, 0.3 / state.range(0), kFirstLiquid);
  const Srg g = grid_for(mesh);
  for (auto _ : state) benchmark::DoNotOptimize(voxelize(mesh, g));
  state.counters["triangles"] = mesh.triangle_count();
  state.counters["ns/triangle"] = benchmark::Counter(double(mesh.triangle_count()) * state.iterations(),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_VoxelizeTriangles)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same 64 spheres (same triangles, same grid) labelled with 1, 4, 16 or 64 materials:
// only the number of phases changes.
void BM_VoxelizeMaterials(benchmark::State& state) {
  const int materials = static_cast<int>(state.range(0));
  SurfaceMesh mesh;
  for (int i = 0; i < 64; ++i) {
    const Vec3 c = Vec3(0.1, 0.1, 0.1) + 0.2 * Vec3(i % 4 + 0.5, i / 4 % 4 + 0.5, i / 16 + 0.5);
    mesh.append(make_icosphere(c, 0.08, 0.01, kFirstLiquid + i % materials));
  }
  const Srg g = grid_for(mesh);
  for (auto _ : state) benchmark::DoNotOptimize(voxelize(mesh, g));
  state.counters["materials"] = materials;
  state.counters["triangles"] = mesh.triangle_count();
}
BENCHMARK(BM_VoxelizeMaterials)->Arg(1)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond)->UseRealTime();

// A 128k-triangle sphere on its band, with the thread count as the argument.
void BM_VoxelizeThreads(benchmark::State& state) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(state.range(0)));
  const SurfaceMesh mesh = make_icosphere({0.5, 0.5, 0.5}, 0.3, 0.3 / 64, kFirstLiquid);
  const Srg g = grid_for(mesh);
  for (auto _ : state) benchmark::DoNotOptimize(voxelize(mesh, g));
  state.counters["threads"] = static_cast<double>(state.range(0));
  state.counters["triangles"] = mesh.triangle_count();
}
BENCHMARK(BM_VoxelizeThreads)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
