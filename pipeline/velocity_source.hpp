// The scene's velocity source as a field the tracker can sample.
#pragma once

#include <memory>

#include "pipeline/scene_desc.hpp"
#include "tracker/velocity_field.hpp"

namespace meniscus::pipeline {

std::unique_ptr<tracker::VelocityField> make_velocity_field(const SceneDesc& scene);

}  // namespace meniscus::pipeline
