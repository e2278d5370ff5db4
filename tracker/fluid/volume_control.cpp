// d_m = -(kp e + ki integral e), e the relative volume error of liquid m.
#include "tracker/fluid/volume_control.hpp"

#include <algorithm>

namespace meniscus::fluid {

std::vector<double> VolumeControl::targets(const std::map<tracker::MaterialId, double>& volumes, int material_count,
                                           double dt) {
  std::vector<double> out(material_count, 0.0);
  const double kp = std::min(kp_, 0.5 / dt), ki = 0.25 * kp * kp;
  for (const auto& [m, v] : volumes) {
    if (m < tracker::kFirstLiquid || m >= material_count || !(v > 0)) continue;
    const auto [it, fresh] = target_.try_emplace(m, v);
    const double e = (v - it->second) / it->second;
    double& integral = integral_[m];
    integral += e * dt;
    out[m] = -(kp * e + ki * integral);
  }
  return out;
}

}  // namespace meniscus::fluid
