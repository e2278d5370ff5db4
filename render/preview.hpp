// Headless OpenGL preview through OSMesa (llvmpipe): per-material colour, two-sided lighting
// with a Fresnel-like rim, 4x multisampling. Fast enough to draw every frame of a run.
#pragma once

#include <memory>

#include "render/image.hpp"
#include "render/render_scene.hpp"

namespace meniscus::render {

struct PreviewOptions {
  int width = 640;
  int height = 480;
  int samples = 4;         ///< multisample count (1 disables)
  bool wireframe = false;  ///< overlay triangle edges
};

class Preview {
 public:
  /// Creates the offscreen GL context; throws std::runtime_error if OSMesa cannot make one.
  explicit Preview(const PreviewOptions& options);
  ~Preview();
  Preview(const Preview&) = delete;
  Preview& operator=(const Preview&) = delete;

  Image render(const RenderScene& scene);
  Image render(const RenderScene& scene, const Camera& camera);

 private:
  struct Gl;
  PreviewOptions options_;
  std::unique_ptr<Gl> gl_;
};

}  // namespace meniscus::render
