// PNG encode/decode through Debian's libstb (its compiled symbols; no *_IMPLEMENTATION here).
#include "render/image.hpp"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <stdexcept>

namespace meniscus::render {

std::vector<std::uint8_t> encode_png(const Image& image) {
  std::vector<std::uint8_t> out;
  auto sink = [](void* ctx, void* data, int size) {
    auto* v = static_cast<std::vector<std::uint8_t>*>(ctx);
    auto* p = static_cast<std::uint8_t*>(data);
    v->insert(v->end(), p, p + size);
  };
  if (!stbi_write_png_to_func(sink, &out, image.width, image.height, 3, image.rgb.data(),
                              image.width * 3)) {
    throw std::runtime_error("PNG encoding failed");
  }
  return out;
}

Eigen::Vector3f RadianceImage::mean() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : pixels) sum += p.cast<double>();
  return (sum / static_cast<double>(std::max<size_t>(1, pixels.size()))).cast<float>();
}

std::vector<std::uint8_t> encode_hdr(const RadianceImage& image) {
  std::vector<std::uint8_t> out;
  auto sink = [](void* ctx, void* data, int size) {
    auto* v = static_cast<std::vector<std::uint8_t>*>(ctx);
    auto* p = static_cast<std::uint8_t*>(data);
    v->insert(v->end(), p, p + size);
  };
  std::vector<float> rgb;
  rgb.reserve(image.pixels.size() * 3);
  for (const auto& p : image.pixels) rgb.insert(rgb.end(), {p.x(), p.y(), p.z()});
  if (!stbi_write_hdr_to_func(sink, &out, image.width, image.height, 3, rgb.data())) {
    throw std::runtime_error("HDR encoding failed");
  }
  return out;
}

RadianceImage decode_hdr(const std::vector<std::uint8_t>& bytes) {
  int w = 0, h = 0, n = 0;
  float* data = stbi_loadf_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &n, 3);
  if (!data) throw std::runtime_error(std::string("HDR decoding failed: ") + stbi_failure_reason());
  RadianceImage img{w, h, std::vector<Eigen::Vector3f>(size_t(w) * h), 0};
  for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = {data[3 * i], data[3 * i + 1], data[3 * i + 2]};
  stbi_image_free(data);
  return img;
}

Image decode_png(const std::vector<std::uint8_t>& bytes) {
  int w = 0, h = 0, n = 0;
  unsigned char* data =
      stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &n, 3);
  if (!data) throw std::runtime_error(std::string("PNG decoding failed: ") + stbi_failure_reason());
  Image img(w, h);
  std::copy(data, data + img.rgb.size(), img.rgb.begin());
  stbi_image_free(data);
  return img;
}

}  // namespace meniscus::render
