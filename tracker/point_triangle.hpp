// Exact closest point on a triangle (Ericson, Real-Time Collision Detection, 5.1.5): the
// distance d_S from grid nodes to mesh triangles (Eq. 4, 16) and RLS redistancing.
#pragma once

#include "base/vec.hpp"

namespace meniscus::tracker {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

inline double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  return (p - closest_point_on_triangle(p, a, b, c)).norm();
}

}  // namespace meniscus::tracker
