// OSMesa preview: an image of the requested size, each material's colour where its body
// projects, the background elsewhere.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "render/camera.hpp"
#include "render/preview.hpp"

namespace meniscus::render {
namespace {

RenderMesh cube(const Vec3f& c, float half, int material) {
  RenderMesh m;
  m.material = material;
  for (int i = 0; i < 8; ++i) {
    m.positions.push_back(c + half * Vec3f(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
  }
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

RenderScene two_cubes() {
  RenderScene s;
  s.materials = {{"red", {1, 0, 0}, 1, 1.33f}, {"green", {0, 1, 0}, 1, 1.33f}};
  s.meshes = {cube({-0.5f, 0, 0}, 0.25f, 0), cube({0.5f, 0, 0}, 0.25f, 1)};
  s.camera.position = {0, 0, 3};
  s.camera.look_at = {0, 0, 0};
  s.camera.fov_deg = 40;
  s.environment.background = {0.2f, 0.3f, 0.4f};
  return s;
}

// Pixel where a world point projects.
std::array<int, 2> project(const RenderScene& s, const Vec3f& p, int w, int h) {
  const Eigen::Vector4f clip = projection_matrix(s.camera, float(w) / h, 0.1f, 10.0f) *
                               view_matrix(s.camera) * Eigen::Vector4f(p.x(), p.y(), p.z(), 1);
  const float x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return {int((x * 0.5f + 0.5f) * w), int((0.5f - y * 0.5f) * h)};  // image rows top-down
}

TEST(Preview, MaterialColoursWhereBodiesProjectBackgroundElsewhere) {
  const int w = 160, h = 120;
  Preview preview({w, h, 4, false});
  const RenderScene scene = two_cubes();
  const Image img = preview.render(scene);
  ASSERT_EQ(img.width, w);
  ASSERT_EQ(img.height, h);
  ASSERT_EQ(img.rgb.size(), size_t(w) * h * 3);

  const auto [rx, ry] = project(scene, {-0.5f, 0, 0.25f}, w, h);
  const auto red = img.pixel(rx, ry);
  EXPECT_GT(red[0], 100);
  EXPECT_GT(red[0], 2 * red[1]);
  EXPECT_GT(red[0], 2 * red[2]);
  const auto [gx, gy] = project(scene, {0.5f, 0, 0.25f}, w, h);
  const auto green = img.pixel(gx, gy);
  EXPECT_GT(green[1], 100);
  EXPECT_GT(green[1], 2 * green[0]);
  EXPECT_GT(green[1], 2 * green[2]);
  // Above the cubes and in the corners: the background, exactly (up to 8-bit rounding).
  for (auto [x, y] : {std::array<int, 2>{0, 0}, {w - 1, h - 1}, {w / 2, 5}, project(scene, {0, 0.6f, 0}, w, h)}) {
    const auto p = img.pixel(x, y);
    EXPECT_NEAR(p[0], 0.2 * 255, 1) << x << "," << y;
    EXPECT_NEAR(p[1], 0.3 * 255, 1) << x << "," << y;
    EXPECT_NEAR(p[2], 0.4 * 255, 1) << x << "," << y;
  }
}

TEST(Preview, ImageIsNotUpsideDown) {
  // One cube above the centre: it must appear in the upper half of the image.
  RenderScene s = two_cubes();
  s.meshes = {cube({0, 0.5f, 0}, 0.2f, 0)};
  Preview preview({64, 64, 1, false});
  const Image img = preview.render(s);
  int top = 0, bottom = 0;
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      if (img.pixel(x, y)[0] > 120) ++(y < 32 ? top : bottom);
    }
  }
  EXPECT_GT(top, 50);
  EXPECT_EQ(bottom, 0);
}

TEST(Preview, TransparentSurfacesBlendWithoutSorting) {
  RenderScene s = two_cubes();
  s.materials[0].opacity = 0.5f;  // the red cube, moved in front of the green one
  s.meshes[0] = cube({0.25f, 0, 0.6f}, 0.25f, 0);
  const int w = 160, h = 120;
  Preview preview({w, h, 4, false});
  const Image img = preview.render(s);
  const auto [ox, oy] = project(s, {0.4f, 0, 0.85f}, w, h);  // red in front of green
  const auto both = img.pixel(ox, oy);
  EXPECT_GT(both[0], 60);
  EXPECT_GT(both[1], 60);
  const auto [rx, ry] = project(s, {0.05f, 0, 0.85f}, w, h);  // red over the background
  const auto red = img.pixel(rx, ry);
  EXPECT_GT(red[0], red[1] + 20);
  EXPECT_GT(red[2], 25);  // the blue-grey background shows through both faces
  // Drawing order does not matter.
  std::swap(s.meshes[0], s.meshes[1]);
  EXPECT_EQ(preview.render(s).rgb, img.rgb);
}

// A fixed small scene against a committed image (made by this renderer on llvmpipe); a
// per-pixel tolerance absorbs rasterizer differences between Mesa versions.
TEST(Preview, MatchesTheReferenceImage) {
  RenderScene s = two_cubes();
  s.materials[0].opacity = 0.5f;
  s.meshes[0] = cube({0.25f, 0, 0.6f}, 0.25f, 0);
  s.camera = orbit(s.camera, 25);
  Preview preview({96, 72, 4, true});
  const Image img = preview.render(s);
  const std::string ref_path = std::string(MENISCUS_SOURCE_DIR) + "/tests/render/data/preview_reference.png";
  if (std::getenv("MENISCUS_WRITE_REFERENCE")) {
    const auto bytes = encode_png(img);
    std::ofstream(ref_path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  }
  std::ifstream in(ref_path, std::ios::binary);
  ASSERT_TRUE(in) << "missing " << ref_path;
  const Image ref = decode_png({std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()});
  ASSERT_EQ(ref.width, img.width);
  ASSERT_EQ(ref.height, img.height);
  int off = 0;
  for (size_t i = 0; i < img.rgb.size(); ++i) off += std::abs(int(img.rgb[i]) - int(ref.rgb[i])) > 12;
  EXPECT_LT(off, int(img.rgb.size() / 100)) << off << " channel values differ by more than 12";
}

TEST(Preview, OrbitKeepsDistanceToTarget) {
  Camera c;
  c.position = {1, 2, 3};
  c.look_at = {0, 1, 0};
  const Camera o = orbit(c, 90);
  EXPECT_NEAR((o.position - o.look_at).norm(), (c.position - c.look_at).norm(), 1e-5);
  EXPECT_NEAR(o.position.y(), 2.0f, 1e-5);
  EXPECT_NEAR(o.position.x(), 3.0f, 1e-5);
}

}  // namespace
}  // namespace meniscus::render
