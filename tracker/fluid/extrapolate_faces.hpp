// Extrapolation of MAC face values from valid faces into invalid ones, layer by layer: each
// invalid face next to valid ones (along the grid axes) takes their mean and becomes valid.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "tracker/fluid/mac_velocity.hpp"

namespace meniscus::fluid {

/// Extends `vel` component by component over at most `layers` layers. `fillable(a, ijk)` says
/// which invalid faces may take a value; `valid` is updated to the faces that have one.
void extrapolate_faces(MacVelocity& vel, std::array<std::vector<std::uint8_t>, 3>& valid, int layers,
                       const std::function<bool(int, const Ijk&)>& fillable);

}  // namespace meniscus::fluid
