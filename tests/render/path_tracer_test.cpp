// Path tracer: white furnace (diffuse and dielectric), an absorbing slab against the Fresnel +
// Beer-Lambert formula, nested dielectrics against exact single interfaces, determinism.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numbers>

#include "render/path_tracer.hpp"

namespace meniscus::render {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// Latitude-longitude sphere, closed, outward. With `part`: 0 whole, 1 upper half, 2 lower half
// (open at the equator, which is a ring of `seg` vertices at y = centre).
RenderMesh uv_sphere(const Vec3f& c, float r, int seg, int material, int part = 0) {
  RenderMesh m;
  m.material = material;
  const int rings = seg / 2;  // even: ring rings/2 is the equator
  const int lo = part == 1 ? 0 : 0, hi = rings;
  std::vector<std::vector<std::uint32_t>> id(rings + 1);
  for (int i = lo; i <= hi; ++i) {
    const float th = kPi * i / rings;
    const int n = (i == 0 || i == rings) ? 1 : seg;
    for (int j = 0; j < n; ++j) {
      const float ph = 2 * kPi * j / seg;
      id[i].push_back(static_cast<std::uint32_t>(m.positions.size()));
      m.positions.push_back(c + r * Vec3f(std::sin(th) * std::cos(ph), std::cos(th), -std::sin(th) * std::sin(ph)));
    }
  }
  auto at = [&](int i, int j) { return id[i].size() == 1 ? id[i][0] : id[i][j % seg]; };
  for (int i = 0; i < rings; ++i) {
    const bool upper = i < rings / 2;
    if ((part == 1 && !upper) || (part == 2 && upper)) continue;
    for (int j = 0; j < seg; ++j) {
      if (i > 0) m.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
      if (i + 1 < rings) m.triangles.push_back({at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)});
    }
  }
  return m;
}

RenderScene furnace(RenderMaterial m) {
  RenderScene s;
  s.materials = {m};
  s.meshes = {uv_sphere(Vec3f::Zero(), 1.0f, 48, 0)};
  s.camera.position = {0, 0, 4};
  s.camera.look_at = {0, 0, 0};
  s.camera.fov_deg = 35;
  s.environment.uniform = true;
  s.environment.uniform_radiance = {1, 1, 1};
  return s;
}

TEST(PathTracer, FurnaceDiffuseSphereOfAlbedoOne) {
  RenderMaterial m;
  m.kind = SurfaceKind::diffuse;
  m.albedo = {1, 1, 1};
  const PathTracer pt(furnace(m), {64, 64, 16, 48, 7, 1});
  const Vec3f mean = pt.render().mean();
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean[c], 1.0f, 0.02f);
}

TEST(PathTracer, FurnaceClearDielectricSphere) {
  RenderMaterial m;
  m.ior = 1.5f;
  const PathTracer pt(furnace(m), {64, 64, 16, 64, 7, 1});
  const Vec3f mean = pt.render().mean();
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean[c], 1.0f, 0.02f);
}

// A box of the given material, closed and outward.
RenderMesh box(const Vec3f& lo, const Vec3f& hi, int material) {
  RenderMesh m;
  m.material = material;
  for (int i = 0; i < 8; ++i) m.positions.push_back({i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z()});
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TEST(PathTracer, AbsorbingSlabMatchesFresnelAndBeerLambert) {
  const float n = 1.33f, d = 0.2f;
  RenderMaterial m;
  m.ior = n;
  m.attenuation_color = {0.4f, 0.7f, 0.9f};
  m.attenuation_distance = d;  // so the slab transmits exactly attenuation_color once
  RenderScene s = furnace(m);
  s.meshes = {box({-20, -20, -d / 2}, {20, 20, d / 2}, 0)};
  s.camera.fov_deg = 2;  // near-normal incidence
  const PathTracer pt(s, {16, 16, 256, 64, 3, 1});
  const Vec3f mean = pt.render().mean();
  // Uniform radiance 1 on both sides: what we see is R + T of the slab with multiple
  // internal reflections, at normal incidence.
  const float r0 = (n - 1) * (n - 1) / ((n + 1) * (n + 1));
  for (int c = 0; c < 3; ++c) {
    const float a = m.attenuation_color[c];
    const float t = (1 - r0) * (1 - r0) * a / (1 - r0 * r0 * a * a);
    const float r = r0 + (1 - r0) * (1 - r0) * r0 * a * a / (1 - r0 * r0 * a * a);
    EXPECT_NEAR(mean[c], r + t, 0.02f * (r + t)) << "channel " << c;
  }
}

// A sphere of liquid A half immersed in liquid B (a cylinder up to y = 0): (a) two closed
// meshes that overlap, resolved by priority; (b) exact single interfaces with their media;
// (c) two closed meshes that touch, as the tracker writes them: B's mesh holds its own,
// reversed copy of the lower hemisphere, at exactly the positions of A's.
enum class Immersion { overlap, exact, coincident };
RenderScene immersed(Immersion mode) {
  const bool exact = mode != Immersion::overlap;
  RenderScene s;
  RenderMaterial a, b;
  a.ior = 1.5f, a.attenuation_color = {0.9f, 0.5f, 0.3f}, a.attenuation_distance = 1.0f, a.priority = 2;
  b.ior = 1.33f, b.attenuation_color = {0.5f, 0.8f, 0.95f}, b.attenuation_distance = 1.5f, b.priority = 1;
  s.materials = {a, b};
  const int seg = 64;
  const float r = 0.6f, rb = 1.2f, depth = 1.0f;
  // Cylinder pieces with `seg` segments matching the sphere's equator.
  auto ring = [&](float radius, float y, int j) {
    const float ph = 2 * kPi * j / seg;
    return Vec3f(radius * std::cos(ph), y, -radius * std::sin(ph));
  };
  RenderMesh cyl;
  cyl.material = 1;
  for (int j = 0; j < seg; ++j) {
    cyl.positions.push_back(ring(r, 0, j));       // inner top ring (the equator), index j
    cyl.positions.push_back(ring(rb, 0, j));      // outer top ring, seg + ... see below
  }
  // Re-index: inner j -> 2j, outer j -> 2j + 1; bottom outer -> 2 seg + j; centres at the end.
  for (int j = 0; j < seg; ++j) cyl.positions.push_back(ring(rb, -depth, j));
  const std::uint32_t top_c = static_cast<std::uint32_t>(cyl.positions.size());
  cyl.positions.push_back({0, 0, 0});
  const std::uint32_t bot_c = top_c + 1;
  cyl.positions.push_back({0, -depth, 0});
  auto in = [&](int j) { return std::uint32_t(2 * (j % seg)); };
  auto out = [&](int j) { return std::uint32_t(2 * (j % seg) + 1); };
  auto bot = [&](int j) { return std::uint32_t(2 * seg + j % seg); };
  for (int j = 0; j < seg; ++j) {
    if (exact) {  // the annulus between the equator and the rim
      cyl.triangles.push_back({in(j), out(j), in(j + 1)});
      cyl.triangles.push_back({in(j + 1), out(j), out(j + 1)});
    } else {  // a full disk through the sphere
      cyl.triangles.push_back({top_c, out(j), out(j + 1)});
    }
    cyl.triangles.push_back({out(j), bot(j), out(j + 1)});
    cyl.triangles.push_back({out(j + 1), bot(j), bot(j + 1)});
    cyl.triangles.push_back({bot_c, bot(j + 1), bot(j)});
  }
  if (mode == Immersion::coincident) {
    RenderMesh cavity = uv_sphere(Vec3f::Zero(), r, seg, 1, 2);
    const std::uint32_t base = static_cast<std::uint32_t>(cyl.positions.size());
    cyl.positions.insert(cyl.positions.end(), cavity.positions.begin(), cavity.positions.end());
    for (const auto& t : cavity.triangles) cyl.triangles.push_back({t[0] + base, t[2] + base, t[1] + base});
    s.meshes = {uv_sphere(Vec3f::Zero(), r, seg, 0), cyl};
  } else if (exact) {
    RenderMesh upper = uv_sphere(Vec3f::Zero(), r, seg, 0, 1), lower = uv_sphere(Vec3f::Zero(), r, seg, 0, 2);
    upper.inside_medium = 0, upper.outside_medium = -1;
    lower.inside_medium = 0, lower.outside_medium = 1;
    cyl.inside_medium = 1, cyl.outside_medium = -1;
    s.meshes = {upper, lower, cyl};
  } else {
    s.meshes = {uv_sphere(Vec3f::Zero(), r, seg, 0), cyl};
  }
  s.camera.position = {0.3f, 1.2f, 3.2f};
  s.camera.look_at = {0, -0.1f, 0};
  s.camera.fov_deg = 40;
  s.environment.uniform = false;
  return s;
}

double mean_difference(const RadianceImage& a, const RadianceImage& b, double* level) {
  double diff = 0;
  *level = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    diff += (a.pixels[i] - b.pixels[i]).cwiseAbs().sum() / 3;
    *level += a.pixels[i].sum() / 3;
  }
  *level /= a.pixels.size();
  return diff / a.pixels.size();
}

TEST(PathTracer, CoincidentContactCopiesMatchExactInterfaces) {
  // Each path that meets the contact crosses both copies as one interface, so it consumes
  // random numbers as with the exact interface: only round-off differs. Before, a path left
  // A into a gap of air between the copies, in a pattern that followed the triangles.
  const PathTracerOptions o{64, 48, 32, 48, 11, 1};
  const RadianceImage a = PathTracer(immersed(Immersion::coincident), o).render();
  const RadianceImage b = PathTracer(immersed(Immersion::exact), o).render();
  double level = 0;
  const double diff = mean_difference(a, b, &level);
  EXPECT_GT(level, 0.1);
  EXPECT_LT(diff, 0.01 * level) << "mean |a - b| " << diff << " of mean radiance " << level;
}

TEST(PathTracer, NestedDielectricsMatchExactInterfaces) {
  const PathTracerOptions o{64, 48, 32, 48, 11, 1};
  const RadianceImage a = PathTracer(immersed(Immersion::overlap), o).render();
  const RadianceImage b = PathTracer(immersed(Immersion::exact), o).render();
  // The two describe the same optics and consume random numbers identically, so the images
  // differ only where hit points differ by round-off: a ring artefact at the contact line
  // would show up as a mean difference far above that.
  double diff = 0, level = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    diff += (a.pixels[i] - b.pixels[i]).cwiseAbs().sum() / 3;
    level += a.pixels[i].sum() / 3;
  }
  diff /= a.pixels.size(), level /= a.pixels.size();
  EXPECT_GT(level, 0.1);
  EXPECT_LT(diff, 0.01 * level) << "mean |a - b| " << diff << " of mean radiance " << level;
}

TEST(PathTracer, EquirectangularMapLightsTheSceneAndShowsWhereItShould) {
  // Left half of the map red, right half blue; with radiance 1 per channel summed over both,
  // a diffuse sphere of albedo 1 sees on average 1/2 in red and blue.
  auto map = std::make_shared<RadianceImage>();
  map->width = 8, map->height = 4;
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 8; ++x) map->pixels.push_back(x < 4 ? Vec3f(1, 0, 0) : Vec3f(0, 0, 1));
  }
  RenderScene s;
  s.environment.map = map;
  s.camera.position = {0, 0, 0};
  s.camera.look_at = {0, 0, -1};
  s.camera.fov_deg = 60;
  const RadianceImage sky = PathTracer(s, {16, 8, 1, 4, 1, 1}).render();
  // Columns left of the centre look at u < 1/2 (red), right of it at u > 1/2 (blue).
  EXPECT_GT(sky.pixels[4 * 16 + 2].x(), 0.9f);
  EXPECT_LT(sky.pixels[4 * 16 + 2].z(), 0.1f);
  EXPECT_GT(sky.pixels[4 * 16 + 13].z(), 0.9f);
  RenderMaterial white;
  white.kind = SurfaceKind::diffuse;
  white.albedo = {1, 1, 1};
  RenderScene f = furnace(white);
  f.environment.uniform = false;
  f.environment.map = map;
  const Vec3f mean = PathTracer(f, {64, 64, 16, 48, 7, 1}).render().mean();
  // The view sees the map's centre band, half red, half blue, and the sphere averages both.
  EXPECT_NEAR(mean.x() + mean.z(), 1.0f, 0.03f);
  EXPECT_NEAR(mean.y(), 0.0f, 1e-6f);
}

TEST(PathTracer, ProgressivePassesEndInTheSameImage) {
  const PathTracer pt(immersed(Immersion::overlap), {32, 24, 8, 24, 3, 1});
  std::vector<int> passes;
  const RadianceImage progressive = pt.render(immersed(Immersion::overlap).camera, [&](const RadianceImage& img, int spp) {
    passes.push_back(spp);
    EXPECT_EQ(img.width, 32);
  });
  EXPECT_EQ(passes, (std::vector<int>{1, 2, 4, 8}));
  const RadianceImage once = pt.render();
  ASSERT_EQ(progressive.pixels.size(), once.pixels.size());
  for (size_t i = 0; i < once.pixels.size(); ++i) ASSERT_EQ(progressive.pixels[i], once.pixels[i]) << i;
}

TEST(PathTracer, DeterministicForAnyThreadCount) {
  auto render = [](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return encode_png(tone_map(PathTracer(immersed(Immersion::overlap), {48, 32, 4, 24, 5, 1}).render()));
  };
  EXPECT_EQ(render(1), render(2));
}

}  // namespace
}  // namespace meniscus::render
