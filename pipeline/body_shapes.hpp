// Signed distance functions of scene bodies (negative inside), for RLS initialisation and for
// meshing shapes that have no direct mesh construction (the slotted sphere).
#pragma once

#include <functional>

#include "pipeline/scene_desc.hpp"

namespace meniscus::pipeline {

/// Every analytic shape (for a glass: the solid of its walls and base); not mesh files.
std::function<double(const Vec3&)> body_sdf(const BodyDesc& body, const Aabb& domain);

/// The body's `perturb` wave at x (its height offset there; 0 without one): amplitude
/// cos(2 pi x'/l) cos(2 pi z'/l), x' and z' from the domain's minimum.
double perturb_wave(const BodyDesc& body, const Aabb& domain, const Vec3& x);

/// The body as an RLS region: its signed distance (waved as `perturb` says) clipped to the
/// domain, so that a pool or a layer ends at the walls.
std::function<double(const Vec3&)> region_sdf(const BodyDesc& body, const Aabb& domain);

/// Radius of the double bulb's cavity (offset by `grow`) at height y, or -1 outside it.
double double_bulb_radius(const BodyDesc& body, double y, double grow);

}  // namespace meniscus::pipeline
