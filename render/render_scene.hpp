// What a renderer draws: plain triangle meshes with a material, a camera and an environment.
// Renderers know nothing about how the surfaces were made (DESIGN.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "render/image.hpp"

namespace meniscus::render {

using Vec3f = Eigen::Vector3f;

enum class SurfaceKind : std::uint8_t {
  dielectric,  ///< smooth Fresnel interface, Beer-Lambert absorption inside (liquids, glass)
  diffuse,     ///< opaque Lambertian (containers, ground)
};

struct RenderMaterial {
  std::string name;
  Vec3f color{0.8f, 0.8f, 0.8f};  ///< base colour of the preview, linear RGB in [0, 1]
  float opacity = 1.0f;           ///< preview only; 1 is opaque
  float ior = 1.33f;
  SurfaceKind kind = SurfaceKind::dielectric;
  Vec3f albedo{0.8f, 0.8f, 0.8f};  ///< diffuse reflectance
  /// Beer-Lambert absorption as in glTF KHR_materials_volume: light keeps `attenuation_color`
  /// of itself after `attenuation_distance`; sigma_a = -ln(c) / d.
  Vec3f attenuation_color{1.0f, 1.0f, 1.0f};
  float attenuation_distance = std::numeric_limits<float>::infinity();
  /// Nested dielectrics (Schmidt & Budge 2002): where two media overlap, the higher priority
  /// one is the medium; surfaces of lower priority media inside it are skipped.
  int priority = 0;
};

struct RenderMesh {
  std::vector<Vec3f> positions;
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< counter-clockwise seen from outside
  int material = 0;                                       ///< index into RenderScene::materials
  /// For surfaces that are exactly one interface (not closed per material): the media behind
  /// and in front of the surface (material indices, -1 = air). Unset (-2): a closed mesh whose
  /// inside is `material`, resolved against other media by priority.
  int inside_medium = -2, outside_medium = -2;
};

struct Camera {
  Vec3f position{0.5f, 0.5f, 2.5f};
  Vec3f look_at{0.5f, 0.5f, 0.5f};
  Vec3f up{0.0f, 1.0f, 0.0f};
  float fov_deg = 40.0f;  ///< vertical field of view
};

struct Environment {
  Vec3f background{0.92f, 0.93f, 0.95f};  ///< sRGB colour behind everything in the preview
  Vec3f light_direction{-0.4f, 1.0f, 0.6f};  ///< towards the key light (and the sun)
  // Path tracer: an analytic sky (horizon-to-zenith gradient, dark below the horizon) and a
  // sun disk; or, when `uniform` is set, a uniform environment of that radiance.
  bool uniform = false;
  Vec3f uniform_radiance{1.0f, 1.0f, 1.0f};
  /// An equirectangular radiance map (e.g. an .hdr), used instead of the analytic sky when set:
  /// +y up, the map's centre column looking along -z.
  std::shared_ptr<const RadianceImage> map;
  float map_intensity = 1.0f;
  Vec3f sky_zenith{0.25f, 0.45f, 0.95f}, sky_horizon{0.9f, 0.95f, 1.0f}, ground_color{0.3f, 0.28f, 0.25f};
  float sky_intensity = 1.0f;
  Vec3f sun_radiance{3000.0f, 2800.0f, 2500.0f};
  float sun_angle_deg = 0.53f;  ///< angular diameter
  /// Optional diffuse ground plane y = ground_height.
  bool ground = false;
  float ground_height = 0.0f;
  Vec3f ground_albedo{0.6f, 0.6f, 0.6f};
};

struct RenderScene {
  std::vector<RenderMesh> meshes;
  std::vector<RenderMaterial> materials;
  Camera camera;
  Environment environment;
};

}  // namespace meniscus::render
