// Generalized winding number of a closed triangle mesh at a point (sum of signed solid angles,
// Van Oosterom & Strackee 1983): 1 inside, 0 outside, robust to small defects.
#pragma once

#include <array>
#include <span>

#include "base/vec.hpp"

namespace meniscus::tracker {

double winding_number(std::span<const Vec3> positions, std::span<const std::array<int, 3>> tris,
                      const Vec3& p);

}  // namespace meniscus::tracker
