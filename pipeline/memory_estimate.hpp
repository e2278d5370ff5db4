// Up-front memory estimate for a scene's grids, so an impossible resolution is rejected
// before anything is allocated.
#pragma once

#include <cstdint>

#include "base/vec.hpp"

namespace meniscus::pipeline {

/// Bytes the grids of a run at this domain and finest resolution may need at most: 128 bytes
/// per cell of the 2h mesh/fluid level (velocities with their BFECC copies, pressure, solver
/// vectors, material) plus 16 bytes per cell of the h level, as if the band filled it.
std::uint64_t estimate_grid_bytes(const Aabb& domain, int resolution);

/// Bytes the fluid solver may need at most at this fluid resolution (cells along the longest
/// axis): 220 bytes per cell, as if every block were stored (velocities and BFECC copies with
/// departure points, pressure and PCG vectors, the per-cell materials and crossings, the solid
/// fractions, the scanning grid of the cell materials).
std::uint64_t estimate_fluid_bytes(const Aabb& domain, int fluid_resolution);

/// Memory this process may use: the environment variable MENISCUS_MEMORY_LIMIT when set (bytes,
/// or a number with K, M, G or T for powers of 1024: a job's limit on a shared node, or a
/// fixed figure for tests), else MemAvailable from /proc/meminfo, else total RAM. Throws
/// InputError for a limit that is not a positive size.
std::uint64_t available_memory_bytes();

}  // namespace meniscus::pipeline
