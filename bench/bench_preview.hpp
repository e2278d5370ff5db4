// Shared by the scenario benchmarks: a preview PNG of a render scene from a given eye.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "render/image.hpp"
#include "render/preview.hpp"
#include "base/vec.hpp"

namespace meniscus::bench {

inline void write_preview_png(render::RenderScene scene, const std::filesystem::path& file, const Vec3& eye,
                              const Vec3& at) {
  scene.camera.position = eye.cast<float>();
  scene.camera.look_at = at.cast<float>();
  scene.camera.fov_deg = 30;
  render::Preview preview({480, 360, 4, false});
  const auto png = render::encode_png(preview.render(scene));
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), png.size());
}

}  // namespace meniscus::bench
