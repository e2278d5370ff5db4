// Shared helpers of the tracker tests.
#pragma once

#include <numbers>

#include "base/vec.hpp"
#include "tracker/regional_level_set.hpp"

namespace meniscus::tracker::testing {

inline Aabb unit_box() {
  Aabb b;
  b.extend(Vec3::Zero());
  b.extend(Vec3::Ones());
  return b;
}

inline double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

/// Whether some node of the RLS carries the region code.
inline bool has_code(const RegionalLevelSet& rls, int code) {
  for (const auto& level : rls.values()) {
    for (const RlsValue& v : level) {
      if (v.code == code) return true;
    }
  }
  return false;
}

}  // namespace meniscus::tracker::testing
