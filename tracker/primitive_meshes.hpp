// Closed, outward-oriented triangle meshes of analytic bodies, used to seed S from a scene.
#pragma once

#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

/// Icosphere whose edges are no longer than about `target_edge` (subdivision level clamped to
/// 1..7, i.e. 80 to 327,680 triangles). Vertices lie on the sphere, so the volume is slightly
/// below 4/3 pi r^3 (0.4% at level 4).
SurfaceMesh make_icosphere(const Vec3& center, double radius, double target_edge, MaterialId m);

/// Box surface split into a lattice of quads of edge at most `target_edge` (at least one cell
/// per side), two triangles per quad.
SurfaceMesh make_box(const Vec3& min, const Vec3& max, double target_edge, MaterialId m);

/// Surface of revolution about the vertical line through `base` (y up): the closed profile
/// polyline of (radius, height) points, counter-clockwise in the (r, y) half-plane; points with
/// radius 0 become poles. `segments` around the axis. Oriented outward.
SurfaceMesh make_lathe(const Vec3& base, const std::vector<std::array<double, 2>>& profile, int segments,
                       MaterialId m);

}  // namespace meniscus::tracker
