// Cost of one topology event against the size of the untouched rest of S (issue "One
// connectivity layer ..."): two overlapping water spheres merge in one topology pass while
// N far spheres that no cell test marks stand around them. Prints, per size, the remesh
// seconds (clip, marching cubes, stitch, local check, splice into S; fastest of three runs),
// the other stages, and whether S is valid with the pair merged into one component.
// Local remeshing means the remesh column stays flat as the untouched part grows.
//   build/bench/remesh_locality [--max N] [--threads N]
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/topology_pass.hpp"

namespace {

using namespace meniscus;
using namespace meniscus::tracker;

constexpr double kH = 0.01, kRadius = 0.1, kSpacing = 0.32;

// The merging pair at the origin, and `far` spheres on a lattice around it, away from it.
SurfaceMesh scene(int far) {
  SurfaceMesh s = make_icosphere({-kRadius + 0.01, 0, 0}, kRadius, kH, kFirstLiquid);
  s.append(make_icosphere({kRadius - 0.01, 0, 0}, kRadius, kH, kFirstLiquid));
  const int side = static_cast<int>(std::ceil(std::cbrt(far + 1.0)));
  int placed = 0;
  for (int k = 0; placed < far; ++k) {
    const int x = k % side, y = k / side % side, z = k / (side * side);
    if (x == 0 && y == 0 && z == 0) continue;  // the pair's place
    s.append(make_icosphere({x * kSpacing + 0.2, y * kSpacing, z * kSpacing}, kRadius, kH, kFirstLiquid + 1));
    ++placed;
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  int max_far = 254, threads = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--max" && i + 1 < argc) {
      max_far = std::atoi(argv[++i]);
    } else if (a == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: remesh_locality [--max N] [--threads N]\n");
      return 2;
    }
  }
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  std::printf("%8s %10s %10s %10s %10s %10s %10s %8s %6s\n", "far", "triangles", "remesh_s", "voxelize_s",
              "distance_s", "cell_test_s", "bookkeep_s", "cells", "valid");
  double first = -1, last = 0;
  for (int far = 4; far <= max_far; far = far * 4 > max_far && far < max_far ? max_far : far * 4) {
    const SurfaceMesh initial = scene(far);
    const int triangles = initial.triangle_count();
    // The fastest of three runs of the same pass: the machines are shared and noisy.
    TopologyStats st;
    bool valid = true;
    for (int rep = 0; rep < 3; ++rep) {
      SurfaceMesh s = initial;
      TopologyMemory memory;
      const TopologyStats r = resolve_topology(s, kH, {}, {}, memory);
      valid = valid && validate(s).ok() && !r.remesh.reverted && validate(s).materials[0].component_volumes.size() == 1;
      if (rep == 0 || r.remesh_seconds < st.remesh_seconds) st = r;
    }
    std::printf("%8d %10d %10.4f %10.4f %10.4f %10.4f %10.4f %8d %6s\n", far, triangles, st.remesh_seconds,
                st.voxelize_seconds, st.distance_seconds, st.cell_test_seconds, st.bookkeeping_seconds,
                st.remesh.cells, valid ? "yes" : "NO");
    std::fflush(stdout);
    if (first < 0) first = st.remesh_seconds;
    last = st.remesh_seconds;
  }
  std::printf("remesh seconds, largest / smallest: %.2f\n", last / first);
  return 0;
}
