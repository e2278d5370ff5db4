// Embree path tracer for liquids: Fresnel dielectrics with total internal reflection,
// Beer-Lambert absorption, nested dielectrics by priority (Schmidt & Budge 2002) so that the
// slightly overlapping closed meshes of touching liquids refract with n_A / n_B, diffuse
// surfaces with next-event estimation of the sun, an analytic sky or a uniform environment.
// Per-pixel seeding: the image does not depend on the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "render/image.hpp"
#include "render/render_scene.hpp"

namespace meniscus::render {

struct PathTracerOptions {
  int width = 640;
  int height = 480;
  int spp = 64;         ///< samples per pixel
  int max_depth = 48;   ///< scattering events (surface passes by priority do not count)
  std::uint64_t seed = 1;
  float exposure = 1.0f;
};

class PathTracer {
 public:
  /// Builds the BVH of every mesh of the scene.
  PathTracer(const RenderScene& scene, const PathTracerOptions& options);
  ~PathTracer();
  PathTracer(const PathTracer&) = delete;
  PathTracer& operator=(const PathTracer&) = delete;

  RadianceImage render(const Camera& camera) const;
  RadianceImage render() const;
  /// Progressive: passes of 1, 2, 4, ... samples per pixel up to spp, `on_pass` called with the
  /// image so far after each. The final image is bit-identical to render(camera).
  RadianceImage render(const Camera& camera, const std::function<void(const RadianceImage&, int spp)>& on_pass) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// ACES filmic tone curve (Narkowicz's fit) after `exposure`, then sRGB encoding to 8 bits.
Image tone_map(const RadianceImage& image, float exposure = 1.0f);

}  // namespace meniscus::render
