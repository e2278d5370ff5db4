// PNG encode/decode through Debian's libstb (its compiled symbols; no *_IMPLEMENTATION here).
#include "render/image.hpp"

#include <stb_image.h>
#include <stb_image_write.h>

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
