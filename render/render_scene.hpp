// What a renderer draws: plain triangle meshes with a material, a camera and an environment.
// Renderers know nothing about how the surfaces were made (DESIGN.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace meniscus::render {

using Vec3f = Eigen::Vector3f;

struct RenderMaterial {
  std::string name;
  Vec3f color{0.8f, 0.8f, 0.8f};  ///< base colour of the preview, linear RGB in [0, 1]
  float opacity = 1.0f;           ///< preview only; 1 is opaque
  float ior = 1.33f;
};

struct RenderMesh {
  std::vector<Vec3f> positions;
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< counter-clockwise seen from outside
  int material = 0;                                       ///< index into RenderScene::materials
};

struct Camera {
  Vec3f position{0.5f, 0.5f, 2.5f};
  Vec3f look_at{0.5f, 0.5f, 0.5f};
  Vec3f up{0.0f, 1.0f, 0.0f};
  float fov_deg = 40.0f;  ///< vertical field of view
};

struct Environment {
  Vec3f background{0.92f, 0.93f, 0.95f};  ///< sRGB colour behind everything in the preview
  Vec3f light_direction{-0.4f, 1.0f, 0.6f};  ///< towards the key light
};

struct RenderScene {
  std::vector<RenderMesh> meshes;
  std::vector<RenderMaterial> materials;
  Camera camera;
  Environment environment;
};

}  // namespace meniscus::render
