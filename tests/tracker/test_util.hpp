// Shared helpers of the tracker tests.
#pragma once

#include "base/vec.hpp"

namespace meniscus::tracker::testing {

inline Aabb unit_box() {
  Aabb b;
  b.extend(Vec3::Zero());
  b.extend(Vec3::Ones());
  return b;
}

}  // namespace meniscus::tracker::testing
