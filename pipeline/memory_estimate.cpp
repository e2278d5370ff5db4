// Grid memory estimate and the machine's available memory.
#include "pipeline/memory_estimate.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

#include "pipeline/input_error.hpp"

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

namespace {

// "8G" -> 8 GiB; 0 for anything else than a positive number with an optional K/M/G/T.
std::uint64_t parse_size(const std::string& text) {
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return 0;
  }
  const std::string unit = text.substr(used);
  const std::string units = "KMGT";
  double scale = 1;
  if (unit.size() == 1 && units.find(unit[0]) != std::string::npos) {
    scale = std::pow(1024.0, 1.0 + units.find(unit[0]));
  } else if (!unit.empty()) {
    return 0;
  }
  return std::isfinite(value) && value > 0 ? static_cast<std::uint64_t>(value * scale) : 0;
}

}  // namespace

std::uint64_t available_memory_bytes() {
  if (const char* limit = std::getenv("MENISCUS_MEMORY_LIMIT")) {
    const std::uint64_t bytes = parse_size(limit);
    if (bytes == 0) {
      throw InputError("MENISCUS_MEMORY_LIMIT=" + std::string(limit).substr(0, 40) +
                       ": expected a positive size in bytes, or with K, M, G or T (e.g. 8G)");
    }
    return bytes;
  }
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
