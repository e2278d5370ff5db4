// Analytic velocity fields: rotation, Enright deformation, curl noise with boundary ramp.
#include "tracker/fluid/analytic_fields.hpp"

#include <cmath>
#include <numbers>

#include "base/check.hpp"

namespace meniscus::fluid {
namespace {

constexpr double kPi = std::numbers::pi;

// splitmix64: a small generator whose sequence is the same on every platform and library,
// so a seed names the same field everywhere (std distributions are not portable).
struct SplitMix {
  std::uint64_t s;
  double uniform() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }
  Vec3 unit_vector() {
    const double z = 2.0 * uniform() - 1.0, phi = 2.0 * kPi * uniform();
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
  }
};

// Bridson's smooth ramp: 0 at s = 0, 1 with zero slope from s = 1 on.
double ramp(double s) {
  if (s >= 1.0) return 1.0;
  if (s <= 0.0) return 0.0;
  return (15.0 / 8.0) * s - (10.0 / 8.0) * s * s * s + (3.0 / 8.0) * s * s * s * s * s;
}
double ramp_slope(double s) {
  if (s >= 1.0 || s <= 0.0) return 0.0;
  return 15.0 / 8.0 - (30.0 / 8.0) * s * s + (15.0 / 8.0) * s * s * s * s;
}

}  // namespace

RotationField::RotationField(const Vec3& center, const Vec3& axis, double period)
    : center_(center), omega_(axis.normalized() * (2.0 * kPi / period)) {
  MENISCUS_CHECK(period > 0 && axis.norm() > 0, "rotation needs a period and an axis");
}

Vec3 RotationField::at(const Vec3& x, double) const { return omega_.cross(x - center_); }

ZonesField::ZonesField(std::vector<FlowZone> zones) : zones_(std::move(zones)) {
  for (FlowZone& z : zones_) {
    MENISCUS_CHECK(z.axis.norm() > 0, "flow zone needs an axis");
    z.axis.normalize();
  }
}

Vec3 ZonesField::at(const Vec3& x, double t) const {
  for (const FlowZone& z : zones_) {
    if (t < z.start || t >= z.end || !z.box.contains(x)) continue;
    const Vec3 d = x - z.center;
    const Vec3 along = d.dot(z.axis) * z.axis;
    return z.velocity + z.rate * (along - 0.5 * (d - along));
  }
  return Vec3::Zero();
}

EnrightField::EnrightField(const Aabb& domain, double period) : domain_(domain), period_(period) {
  MENISCUS_CHECK(period > 0, "Enright field needs a positive period");
}

Vec3 EnrightField::at(const Vec3& x, double t) const {
  const Vec3 size = domain_.size();
  const Vec3 s = (x - domain_.min).cwiseQuotient(size);
  const double c = std::cos(kPi * t / period_);
  const double sx = std::sin(kPi * s.x()), sy = std::sin(kPi * s.y()), sz = std::sin(kPi * s.z());
  const double s2x = std::sin(2 * kPi * s.x()), s2y = std::sin(2 * kPi * s.y()),
               s2z = std::sin(2 * kPi * s.z());
  const Vec3 unit(2.0 * sx * sx * s2y * s2z, -s2x * sy * sy * s2z, -s2x * s2y * sz * sz);
  return c * unit.cwiseProduct(size);
}

CurlNoiseField::CurlNoiseField(const Aabb& domain, const CurlNoiseOptions& o)
    : domain_(domain), width_(o.boundary_width) {
  MENISCUS_CHECK(o.scale > 0 && o.modes > 0 && o.boundary_width > 0, "bad curl-noise options");
  SplitMix rng{o.seed};
  const double k0 = 2.0 * kPi / o.scale;
  for (int i = 0; i < o.modes; ++i) {
    Mode m;
    m.k = rng.unit_vector() * k0 * (0.75 + 0.5 * rng.uniform());
    // |curl psi| of one mode is |k x a|; scale so the sum has about the requested speed.
    m.a = rng.unit_vector() * (o.amplitude / (m.k.norm() * std::sqrt(0.5 * o.modes)));
    m.phase = 2.0 * kPi * rng.uniform();
    m.omega = o.time_frequency * (2.0 * rng.uniform() - 1.0);
    modes_.push_back(m);
  }
}

Vec3 CurlNoiseField::at(const Vec3& x, double t) const {
  Vec3 psi = Vec3::Zero(), curl = Vec3::Zero();
  for (const Mode& m : modes_) {
    const double arg = m.k.dot(x) + m.phase + m.omega * t;
    psi += m.a * std::sin(arg);
    curl += m.k.cross(m.a) * std::cos(arg);
  }
  // Distance to the nearest wall and the inward normal of that wall.
  double d = std::numeric_limits<double>::infinity();
  Vec3 n = Vec3::Zero();
  for (int a = 0; a < 3; ++a) {
    const double lo = x[a] - domain_.min[a], hi = domain_.max[a] - x[a];
    if (lo < d) d = lo, n = Vec3::Unit(a);
    if (hi < d) d = hi, n = -Vec3::Unit(a);
  }
  const double s = d / width_;
  // curl(r psi) = r curl(psi) + grad(r) x psi.
  return ramp(s) * curl + (ramp_slope(s) / width_) * n.cross(psi);
}

}  // namespace meniscus::fluid
