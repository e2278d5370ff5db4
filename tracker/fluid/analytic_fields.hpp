// Analytic velocity fields that drive the tracker without the fluid solver: rigid rotation,
// the Enright deformation test (Enright et al. 2002) and divergence-free curl noise.
#pragma once

#include <cstdint>
#include <vector>

#include "tracker/velocity_field.hpp"

namespace meniscus::fluid {


/// Rigid rotation about the line through `center` along `axis`, one turn per `period`.
class RotationField final : public tracker::VelocityField {
 public:
  RotationField(const Vec3& center, const Vec3& axis, double period);
  Vec3 at(const Vec3& x, double t) const override;

 private:
  Vec3 center_, omega_;
};

/// The Enright 3D deformation field on the unit cube, mapped onto `domain` axis by axis and
/// modulated by cos(pi t / period), so that the flow reverses and undoes itself at t = period.
class EnrightField final : public tracker::VelocityField {
 public:
  EnrightField(const Aabb& domain, double period);
  Vec3 at(const Vec3& x, double t) const override;

 private:
  Aabb domain_;
  double period_;
};

/// One zone of a kinematic field: inside `box` and between times start and end, a uniform
/// velocity plus an axisymmetric strain u = s ((x - c).a) a - s/2 (the rest of x - c), which
/// is divergence-free; s > 0 stretches along the axis a and thins towards it.
struct FlowZone {
  Aabb box;
  double start = 0.0, end = 1e30;
  Vec3 velocity = Vec3::Zero();
  Vec3 center = Vec3::Zero();
  Vec3 axis = Vec3(0, 1, 0);
  double rate = 0.0;
};

/// Piecewise kinematic flow: each point moves with the first active zone that holds it, or
/// rests. For scenes that stage merges, contacts and pinches side by side: zones that move
/// towards each other push bodies together (the flow is discontinuous between them, which a
/// smooth field never is, so bodies really meet).
class ZonesField final : public tracker::VelocityField {
 public:
  explicit ZonesField(std::vector<FlowZone> zones);
  Vec3 at(const Vec3& x, double t) const override;

 private:
  std::vector<FlowZone> zones_;
};

struct CurlNoiseOptions {
  std::uint64_t seed = 1;
  double scale = 0.25;       ///< dominant wavelength, in domain units
  double amplitude = 0.5;    ///< typical speed, in domain units per second
  int modes = 24;            ///< number of random Fourier modes of the vector potential
  double boundary_width = 0.1;  ///< ramp width at the domain walls, in domain units
  double time_frequency = 0.5;  ///< how fast the pattern drifts, in radians per second
};

/// Divergence-free noise u = curl(r * psi): psi is a seeded sum of Fourier modes, r ramps to 0
/// at the domain walls (Bridson et al. 2007), so the flow is tangential there and keeps
/// bodies inside the domain. Exactly divergence-free, since it is a curl.
class CurlNoiseField final : public tracker::VelocityField {
 public:
  CurlNoiseField(const Aabb& domain, const CurlNoiseOptions& options);
  Vec3 at(const Vec3& x, double t) const override;

 private:
  struct Mode {
    Vec3 k, a;  // wave vector and potential amplitude
    double phase, omega;
  };
  Aabb domain_;
  double width_;
  std::vector<Mode> modes_;
};

}  // namespace meniscus::fluid
