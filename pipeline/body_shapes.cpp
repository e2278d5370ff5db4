// Signed distances of analytic bodies; CSG by min/max (exact outside the slot's corners).
#include "pipeline/body_shapes.hpp"

#include <algorithm>
#include <cmath>

#include "base/check.hpp"

namespace meniscus::pipeline {
namespace {

double box_sdf(const Vec3& x, const Vec3& lo, const Vec3& hi) {
  const Vec3 c = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  const Vec3 q = (x - c).cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Cavity of two spheres on a vertical axis joined by a neck cylinder between their centres
// (also the dumbbell body).
double double_bulb_cavity(const BodyDesc& b, const Vec3& x) {
  const Vec3 lo = b.center - Vec3(0, 0.5 * b.height, 0), hi = b.center + Vec3(0, 0.5 * b.height, 0);
  const double rr = std::hypot(x.x() - b.center.x(), x.z() - b.center.z());
  const double dr = rr - b.neck, dy = std::abs(x.y() - b.center.y()) - 0.5 * b.height;
  const double neck = std::hypot(std::max(dr, 0.0), std::max(dy, 0.0)) + std::min(std::max(dr, dy), 0.0);
  return std::min({(x - lo).norm() - b.radius, (x - hi).norm() - b.radius, neck});
}

}  // namespace

double double_bulb_radius(const BodyDesc& b, double y, double grow) {
  const double R = b.radius + grow, y1 = b.center.y() - 0.5 * b.height, y2 = b.center.y() + 0.5 * b.height;
  double r = -1;
  for (const double yc : {y1, y2}) {
    if (std::abs(y - yc) <= R) r = std::max(r, std::sqrt(std::max(0.0, R * R - (y - yc) * (y - yc))));
  }
  if (y >= y1 && y <= y2) r = std::max(r, b.neck + grow);
  return r;
}

std::function<double(const Vec3&)> body_sdf(const BodyDesc& b, const Aabb& domain) {
  switch (b.shape) {
    case BodyShape::sphere:
      return [c = b.center, r = b.radius](const Vec3& x) { return (x - c).norm() - r; };
    case BodyShape::hemisphere:  // the half above the plane through the centre
      return [c = b.center, r = b.radius](const Vec3& x) { return std::max((x - c).norm() - r, c.y() - x.y()); };
    case BodyShape::box:
      return [lo = b.min, hi = b.max](const Vec3& x) { return box_sdf(x, lo, hi); };
    case BodyShape::layer:
      return [y = b.height](const Vec3& x) { return x.y() - y; };
    case BodyShape::slotted_sphere: {
      // The slot runs through the sphere along z, from its lowest point up by slot_depth.
      const double reach = 4 * (b.radius + domain.size().maxCoeff());
      const Vec3 lo(b.center.x() - 0.5 * b.slot_width, b.center.y() - b.radius - reach, b.center.z() - reach);
      const Vec3 hi(b.center.x() + 0.5 * b.slot_width, b.center.y() - b.radius + b.slot_depth, b.center.z() + reach);
      return [c = b.center, r = b.radius, lo, hi](const Vec3& x) {
        return std::max((x - c).norm() - r, -box_sdf(x, lo, hi));
      };
    }
    case BodyShape::cylinder:
      return [c = b.center, r = b.radius, h = b.height](const Vec3& x) {
        const double dr = std::hypot(x.x() - c.x(), x.z() - c.z()) - r;
        const double dy = std::abs(x.y() - (c.y() + 0.5 * h)) - 0.5 * h;
        return std::hypot(std::max(dr, 0.0), std::max(dy, 0.0)) + std::min(std::max(dr, dy), 0.0);
      };
    case BodyShape::glass:
      // The solid of the glass: its outer cylinder less the cavity above the base.
      return [c = b.center, r = b.radius, h = b.height, w = b.wall, bt = b.base](const Vec3& x) {
        const double rr = std::hypot(x.x() - c.x(), x.z() - c.z());
        const auto cylinder = [&](double radius, double y0, double y1) {
          const double dr = rr - radius, dy = std::abs(x.y() - 0.5 * (y0 + y1)) - 0.5 * (y1 - y0);
          return std::hypot(std::max(dr, 0.0), std::max(dy, 0.0)) + std::min(std::max(dr, dy), 0.0);
        };
        return std::max(cylinder(r, c.y(), c.y() + h), -cylinder(r - w, c.y() + bt, c.y() + 2 * h));
      };
    case BodyShape::double_bulb:
      // The shell between the cavity and the cavity grown by the wall.
      return [b](const Vec3& x) {
        const double c = double_bulb_cavity(b, x);
        return std::max(-c, c - b.wall);
      };
    case BodyShape::dumbbell:
      return [b](const Vec3& x) { return double_bulb_cavity(b, x); };
    case BodyShape::mesh:
      break;
  }
  MENISCUS_CHECK(false, "body has no signed distance function");
}

double perturb_wave(const BodyDesc& b, const Aabb& domain, const Vec3& x) {
  if (b.perturb_amplitude == 0) return 0.0;
  constexpr double kPi = 3.14159265358979;  // as the meshes' waves have always had it (runs repeat)
  const double k = 2 * kPi / b.perturb_wavelength;
  return b.perturb_amplitude * std::cos(k * (x.x() - domain.min.x())) * std::cos(k * (x.z() - domain.min.z()));
}

std::function<double(const Vec3&)> region_sdf(const BodyDesc& b, const Aabb& domain) {
  std::function<double(const Vec3&)> sdf = body_sdf(b, domain);
  if (b.perturb_amplitude != 0) {
    // The mesh moves the face's vertices by the wave; here space is moved by it near the face,
    // fading out over half a wavelength, so the body's other faces stay and two bodies with the
    // same wave share their waved contact.
    sdf = [sdf, b, domain](const Vec3& x) {
      const double fade = std::max(0.0, 1.0 - std::abs(x.y() - b.perturb_height) / (0.5 * b.perturb_wavelength));
      return sdf(Vec3(x.x(), x.y() - fade * perturb_wave(b, domain, x), x.z()));
    };
  }
  return [sdf, lo = domain.min, hi = domain.max](const Vec3& x) { return std::max(sdf(x), box_sdf(x, lo, hi)); };
}

}  // namespace meniscus::pipeline
