// Velocity source factory: analytic fields of tracker/fluid/.
#include "pipeline/velocity_source.hpp"

#include "tracker/fluid/analytic_fields.hpp"

namespace meniscus::pipeline {

std::unique_ptr<tracker::VelocityField> make_velocity_field(const SceneDesc& scene) {
  const VelocityDesc& v = scene.velocity;
  switch (v.type) {
    case VelocityType::rotation:
      return std::make_unique<fluid::RotationField>(v.center, v.axis, v.period);
    case VelocityType::enright:
      return std::make_unique<fluid::EnrightField>(scene.domain, v.period);
    case VelocityType::curl_noise:
      return std::make_unique<fluid::CurlNoiseField>(scene.domain, v.curl_noise);
  }
  return nullptr;
}

}  // namespace meniscus::pipeline
