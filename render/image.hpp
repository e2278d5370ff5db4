// 8-bit RGB images, top row first, and their PNG encoding (stb).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace meniscus::render {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3 bytes, rows top to bottom

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3, 0) {}
  std::array<std::uint8_t, 3> pixel(int x, int y) const {
    const size_t i = (static_cast<size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

/// Linear radiance, rows top to bottom (the path tracer's output).
struct RadianceImage {
  int width = 0, height = 0;
  std::vector<Eigen::Vector3f> pixels;
  std::uint64_t rays = 0;  ///< closest-hit rays traced, shadow rays included
  Eigen::Vector3f mean() const;
};

/// Radiance HDR (RGBE) bytes of a linear image, for compositing outside meniscus.
std::vector<std::uint8_t> encode_hdr(const RadianceImage& image);
/// Decodes Radiance HDR bytes; throws std::runtime_error on failure.
RadianceImage decode_hdr(const std::vector<std::uint8_t>& bytes);

/// PNG bytes of the image (write them with an atomic file write).
std::vector<std::uint8_t> encode_png(const Image& image);
/// Decodes PNG bytes; throws std::runtime_error with stb's reason on failure.
Image decode_png(const std::vector<std::uint8_t>& bytes);

}  // namespace meniscus::render
