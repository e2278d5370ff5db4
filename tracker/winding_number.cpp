// Winding number by summed solid angles; O(triangles) per query.
#include "tracker/winding_number.hpp"

#include <cmath>
#include <numbers>

namespace meniscus::tracker {

double winding_number(std::span<const Vec3> positions, std::span<const std::array<int, 3>> tris,
                      const Vec3& p) {
  double sum = 0.0;
  for (const auto& t : tris) {
    const Vec3 a = positions[t[0]] - p, b = positions[t[1]] - p, c = positions[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * std::numbers::pi);
}

}  // namespace meniscus::tracker
