// PNG encode/decode round trip through libstb.
#include <gtest/gtest.h>

#include "render/image.hpp"

namespace meniscus::render {
namespace {

TEST(Png, RoundTripIsLossless) {
  Image img(7, 5);
  for (size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = static_cast<std::uint8_t>(i * 37 % 256);
  const auto bytes = encode_png(img);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes[1], 'P');
  const Image back = decode_png(bytes);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.rgb, img.rgb);
}

TEST(Hdr, RoundTripKeepsRadianceWithinRgbePrecision) {
  RadianceImage img{3, 2, {}, 0};
  for (int i = 0; i < 6; ++i) img.pixels.push_back({0.01f * (i + 1), 2.5f * i, 1000.0f});
  const RadianceImage back = decode_hdr(encode_hdr(img));
  ASSERT_EQ(back.width, 3);
  ASSERT_EQ(back.height, 2);
  for (int i = 0; i < 6; ++i) {
    for (int c = 0; c < 3; ++c) {
      // RGBE keeps 8 mantissa bits relative to the largest channel of a pixel.
      EXPECT_NEAR(back.pixels[i][c], img.pixels[i][c], 0.01f * img.pixels[i].maxCoeff()) << i << " " << c;
    }
  }
}

TEST(Png, GarbageIsRejected) {
  EXPECT_THROW(decode_png({1, 2, 3, 4}), std::runtime_error);
}

}  // namespace
}  // namespace meniscus::render
