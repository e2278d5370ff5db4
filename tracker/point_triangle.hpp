// Exact closest point on a triangle (Ericson, Real-Time Collision Detection, 5.1.5): the
// distance d_S from grid nodes to mesh triangles (Eq. 4, 16) and RLS redistancing; and the
// ray-triangle hit that thin-sheet, tangled-sheet and feature-size tests shoot.
#pragma once

#include <limits>
#include <optional>

#include "base/vec.hpp"

namespace meniscus::tracker {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

inline double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  return (p - closest_point_on_triangle(p, a, b, c)).norm();
}

/// Distance along the ray o + s d (|d| = 1) to triangle abc, if it is hit at s in (0, reach]
/// (Moller-Trumbore).
std::optional<double> ray_triangle(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c,
                                   double reach = std::numeric_limits<double>::infinity());

}  // namespace meniscus::tracker
