// Look-at and perspective matrices, and the orbit used by turntables.
#include "render/camera.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace meniscus::render {

Mat4f view_matrix(const Camera& c) {
  const Vec3f f = (c.look_at - c.position).normalized();
  const Vec3f s = f.cross(c.up).normalized();
  const Vec3f u = s.cross(f);
  Mat4f m = Mat4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(c.position);
  m(1, 3) = -u.dot(c.position);
  m(2, 3) = f.dot(c.position);
  return m;
}

Mat4f projection_matrix(const Camera& c, float aspect, float n, float f) {
  const float t = 1.0f / std::tan(0.5f * c.fov_deg * std::numbers::pi_v<float> / 180.0f);
  Mat4f m = Mat4f::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (f + n) / (n - f);
  m(2, 3) = 2.0f * f * n / (n - f);
  m(3, 2) = -1.0f;
  return m;
}

Camera orbit(const Camera& c, float angle_deg) {
  const Eigen::AngleAxisf rot(angle_deg * std::numbers::pi_v<float> / 180.0f, c.up.normalized());
  Camera out = c;
  out.position = c.look_at + rot * (c.position - c.look_at);
  return out;
}

}  // namespace meniscus::render
