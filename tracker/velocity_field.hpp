// What the tracker needs of a velocity source: a velocity at any point and time. Analytic
// fields and the fluid solver (tracker/fluid/) both provide one.
#pragma once

#include "base/vec.hpp"

namespace meniscus::tracker {

class VelocityField {
 public:
  virtual ~VelocityField() = default;
  /// Velocity at position x and time t. Must be safe to call from several threads at once.
  virtual Vec3 at(const Vec3& x, double t) const = 0;
};

}  // namespace meniscus::tracker
