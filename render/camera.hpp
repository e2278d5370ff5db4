// Camera matrices shared by the renderers (column-major, OpenGL clip conventions).
#pragma once

#include <Eigen/Core>

#include "render/render_scene.hpp"

namespace meniscus::render {

using Mat4f = Eigen::Matrix4f;

Mat4f view_matrix(const Camera& camera);
Mat4f projection_matrix(const Camera& camera, float aspect, float near_plane, float far_plane);

/// Camera placed on a circle around its look_at point, `angle_deg` further round the up axis
/// (for turntables).
Camera orbit(const Camera& camera, float angle_deg);

}  // namespace meniscus::render
