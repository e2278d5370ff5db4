// RK3 mesh advection throughput (paper §4) in a curl-noise field: vertices per second for
// growing icospheres, single-threaded against all threads in the same run.
//   build/bench/bench_advect_mesh
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "tracker/advect_mesh.hpp"
#include "tracker/fluid/analytic_fields.hpp"
#include "tracker/primitive_meshes.hpp"

namespace {

using namespace meniscus;

void BM_AdvectMesh(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  Aabb domain;
  domain.extend(Vec3::Zero());
  domain.extend(Vec3::Ones());
  const fluid::CurlNoiseField u(domain, {});
  tracker::SurfaceMesh mesh =
      tracker::make_icosphere({0.5, 0.5, 0.5}, 0.3, 1.0 / static_cast<double>(state.range(0)), tracker::kFirstLiquid);
  double t = 0;
  for (auto _ : state) {
    tracker::advect_mesh(mesh, u, t, 1e-3);
    t += 1e-3;
  }
  state.counters["vertices"] = mesh.vertex_count();
  state.counters["vertices/s"] =
      benchmark::Counter(double(mesh.vertex_count()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AdvectMesh)->ArgsProduct({{32, 128}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
