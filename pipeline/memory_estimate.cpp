// Grid memory estimate and the machine's available memory.
#include "pipeline/memory_estimate.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

namespace meniscus::pipeline {

std::uint64_t estimate_grid_bytes(const Aabb& domain, int resolution) {
  const Vec3 size = domain.size();
  const double h = size.maxCoeff() / resolution;
  double fine = 1.0, coarse = 1.0;
  for (int a = 0; a < 3; ++a) {
    fine *= std::ceil(size[a] / h);
    coarse *= std::ceil(size[a] / (2 * h));
  }
  return static_cast<std::uint64_t>(128.0 * coarse + 16.0 * fine);
}

std::uint64_t estimate_fluid_bytes(const Aabb& domain, int fluid_resolution) {
  const Vec3 size = domain.size();
  const double dx = size.maxCoeff() / fluid_resolution;
  double cells = 1.0;
  for (int a = 0; a < 3; ++a) cells *= std::max(2.0, std::ceil(size[a] / dx - 1e-6));
  return static_cast<std::uint64_t>(220.0 * cells);
}

std::uint64_t available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::uint64_t kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit) {
    if (key == "MemAvailable:") return kb * 1024;
  }
  return static_cast<std::uint64_t>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGE_SIZE);
}

}  // namespace meniscus::pipeline
