// Embree path tracer: one Embree geometry per mesh; paths carry the list of closed media they
// are inside and the highest-priority one is the medium; lower-priority surfaces inside it
// are passed without scattering, and repeated reports of one surface are dropped. Two closed
// media's coincident copies of a contact (the tracker's meshes: the same three positions,
// opposite orientation) are crossed as one interface, both media changing at once.
#include "render/path_tracer.hpp"

#include "base/check.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstring>
#include <unordered_map>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "render/camera.hpp"

namespace meniscus::render {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// PCG32: small, fast, and seeded per pixel and sample, so work order never matters.
struct Rng {
  std::uint64_t state, inc;
  Rng(std::uint64_t seed, std::uint64_t stream) : state(0), inc((stream << 1) | 1) {
    next();
    state += seed;
    next();
  }
  std::uint32_t next() {
    const std::uint64_t old = state;
    state = old * 6364136223846793005ULL + inc;
    const std::uint32_t x = static_cast<std::uint32_t>(((old >> 18) ^ old) >> 27);
    const std::uint32_t rot = static_cast<std::uint32_t>(old >> 59);
    return (x >> rot) | (x << ((32 - rot) & 31));
  }
  float uniform() { return (next() >> 8) * 0x1.0p-24f; }
};

Vec3f exp3(const Vec3f& v) { return {std::exp(v.x()), std::exp(v.y()), std::exp(v.z())}; }

float fresnel(float cos_i, float cos_t, float n1, float n2) {
  const float rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t);
  const float rp = (n2 * cos_i - n1 * cos_t) / (n2 * cos_i + n1 * cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

// An orthonormal frame around n (Duff et al. 2017).
void frame(const Vec3f& n, Vec3f& t, Vec3f& b) {
  const float s = std::copysign(1.0f, n.z());
  const float a = -1.0f / (s + n.z()), c = n.x() * n.y() * a;
  t = {1 + s * n.x() * n.x() * a, s * c, -s * n.x()};
  b = {c, s + n.y() * n.y() * a, -n.y()};
}

// For every triangle of a closed dielectric medium, the other such mesh holding a triangle at
// exactly its three positions (a contact's coincident copy), or -1.
std::vector<std::vector<int>> coincident_copies(const RenderScene& scene) {
  using Key = std::array<float, 9>;
  auto key_of = [](const RenderMesh& m, const std::array<std::uint32_t, 3>& t) {
    std::array<Vec3f, 3> p{m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]};
    std::sort(p.begin(), p.end(), [](const Vec3f& a, const Vec3f& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    });
    Key k;
    for (int i = 0; i < 3; ++i) std::memcpy(&k[3 * i], p[i].data(), 3 * sizeof(float));
    return k;
  };
  std::vector<std::vector<int>> twin(scene.meshes.size());
  struct KeyHash {
    size_t operator()(const Key& k) const {
      size_t h = 1469598103934665603ull;
      const auto* b = reinterpret_cast<const unsigned char*>(k.data());
      for (size_t i = 0; i < sizeof(Key); ++i) h = (h ^ b[i]) * 1099511628211ull;
      return h;
    }
  };
  std::unordered_map<Key, std::pair<int, int>, KeyHash> seen;  // key -> (mesh, triangle)
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const RenderMesh& m = scene.meshes[i];
    twin[i].assign(m.triangles.size(), -1);
    if (m.inside_medium != -2 || scene.materials[m.material].kind == SurfaceKind::diffuse) continue;
    for (size_t t = 0; t < m.triangles.size(); ++t) {
      const auto [it, fresh] = seen.try_emplace(key_of(m, m.triangles[t]), static_cast<int>(i), static_cast<int>(t));
      if (fresh || it->second.first == static_cast<int>(i)) continue;
      twin[i][t] = it->second.first;
      twin[it->second.first][it->second.second] = static_cast<int>(i);
    }
  }
  return twin;
}

}  // namespace

struct PathTracer::Impl {
  RenderScene scene;
  PathTracerOptions options;
  RTCDevice device = nullptr;
  RTCScene bvh = nullptr;
  std::vector<Vec3f> sigma;  // absorption per material
  std::vector<std::vector<int>> twin_mesh;  // per mesh, per triangle: the mesh holding its coincident copy, or -1
  float eps = 1e-4f;         // ray offset, relative to the scene's size
  static constexpr float kFar = 1e30f;
  Vec3f sun_dir;
  float sun_cos = 1.0f, sun_solid_angle = 0.0f;

  struct Hit {
    bool hit = false;
    float t = 0;
    int mesh = -1;  // -1: the ground plane
    Vec3f n;        // outward (for the ground: up)
    int triangle = -1;
  };

  static thread_local std::uint64_t rays_traced;

  Hit trace(const Vec3f& org, const Vec3f& dir, float tfar) const {
    ++rays_traced;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    rh.ray.org_x = org.x(), rh.ray.org_y = org.y(), rh.ray.org_z = org.z();
    rh.ray.dir_x = dir.x(), rh.ray.dir_y = dir.y(), rh.ray.dir_z = dir.z();
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = tfar;
    rh.ray.mask = ~0u;
    rh.ray.flags = 0;
    rh.ray.time = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(bvh, &ctx, &rh);
    Hit h;
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
      const RenderMesh& m = scene.meshes[rh.hit.geomID];
      const auto& tri = m.triangles[rh.hit.primID];
      const Vec3f& a = m.positions[tri[0]];
      h = {true, rh.ray.tfar, static_cast<int>(rh.hit.geomID),
           (m.positions[tri[1]] - a).cross(m.positions[tri[2]] - a).normalized(), static_cast<int>(rh.hit.primID)};
    }
    const Environment& env = scene.environment;
    if (env.ground && dir.y() != 0.0f) {
      const float t = (env.ground_height - org.y()) / dir.y();
      if (t > 0 && t < (h.hit ? h.t : tfar)) h = {true, t, -1, Vec3f(0, 1, 0)};
    }
    return h;
  }

  Vec3f environment(const Vec3f& d, bool with_sun) const {
    const Environment& env = scene.environment;
    if (env.uniform) return env.uniform_radiance;
    if (env.map) {  // bilinear lookup in the equirectangular map
      const RadianceImage& m = *env.map;
      const float u = (std::atan2(d.x(), -d.z()) / (2 * kPi) + 0.5f) * m.width - 0.5f;
      const float v = std::acos(std::clamp(d.y(), -1.0f, 1.0f)) / kPi * m.height - 0.5f;
      const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
      const float fx = u - x0, fy = v - y0;
      auto at = [&](int x, int y) {
        x = ((x % m.width) + m.width) % m.width;
        y = std::clamp(y, 0, m.height - 1);
        return m.pixels[size_t(y) * m.width + x];
      };
      const Vec3f c = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
                      fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
      return env.map_intensity * c;
    }
    Vec3f c = d.y() > 0 ? Vec3f(env.sky_horizon + (env.sky_zenith - env.sky_horizon) * std::sqrt(d.y()))
                        : env.ground_color;
    c *= env.sky_intensity;
    if (with_sun && d.dot(sun_dir) >= sun_cos) c += env.sun_radiance;
    return c;
  }

  float ior(int medium) const { return medium < 0 ? 1.0f : scene.materials[medium].ior; }

  // The medium of a list of closed media: the highest priority (then the latest entered).
  int medium_of(const std::vector<int>& media) const {
    int best = -1;
    for (int m : media) {
      if (best < 0 || scene.materials[m].priority >= scene.materials[best].priority) best = m;
    }
    return best;
  }

  // A diffuse bounce at p: next-event estimates of the sun and the sky into L, then the path
  // goes on from p in a cosine-weighted direction, its throughput times the albedo. Returns
  // whether the sun was sampled (then the path's own sight of it is not counted again).
  bool scatter_diffuse(const Hit& h, const Vec3f& p, Vec3f& org, Vec3f& dir, Vec3f& beta, Vec3f& L, Rng& rng) const {
    const Vec3f albedo = h.mesh < 0 ? scene.environment.ground_albedo
                                    : scene.materials[scene.meshes[h.mesh].material].albedo;
    const Vec3f n = h.n.dot(dir) < 0 ? h.n : Vec3f(-h.n);
    const Vec3f o = p + eps * n;
    bool sun_sampled = false;
    if (!scene.environment.uniform && !scene.environment.map && sun_solid_angle > 0 && n.dot(sun_dir) > 0) {
      // Next-event estimation of the sun: its radiance over its solid angle.
      Vec3f t, b;
      frame(sun_dir, t, b);
      const float u1 = rng.uniform(), u2 = rng.uniform();
      const float cos_a = 1 - u1 * (1 - sun_cos), sin_a = std::sqrt(std::max(0.0f, 1 - cos_a * cos_a));
      const Vec3f wi = (cos_a * sun_dir + sin_a * std::cos(2 * kPi * u2) * t + sin_a * std::sin(2 * kPi * u2) * b).normalized();
      if (n.dot(wi) > 0 && !trace(o, wi, kFar).hit) {
        L += beta.cwiseProduct(albedo).cwiseProduct(scene.environment.sun_radiance) * (n.dot(wi) * sun_solid_angle / kPi);
      }
      sun_sampled = true;
    }
    // Cosine-weighted directions around n: one for next-event estimation of the sky (its
    // radiance where the shadow ray escapes), one to continue the path. The continuation
    // then adds no sky where it escapes directly, so the sky is counted once.
    Vec3f t, b;
    frame(n, t, b);
    auto cosine_dir = [&] {
      const float r = std::sqrt(rng.uniform()), phi = 2 * kPi * rng.uniform();
      return Vec3f(r * std::cos(phi) * t + r * std::sin(phi) * b + std::sqrt(std::max(0.0f, 1 - r * r)) * n).normalized();
    };
    const Vec3f wsky = cosine_dir();
    if (!trace(o, wsky, kFar).hit) L += beta.cwiseProduct(albedo).cwiseProduct(environment(wsky, false));
    dir = cosine_dir();
    org = o;
    beta = beta.cwiseProduct(albedo);
    return sun_sampled;
  }

  Vec3f radiance(Vec3f org, Vec3f dir, Rng& rng) const {
    Vec3f L = Vec3f::Zero(), beta = Vec3f::Ones();
    float eta_scale = 1.0f;
    std::vector<int> media;
    bool sun_seen_by_nee = false, sky_sampled = false;
    int scatters = 0, passes = 0, last_mesh = -2;
    bool last_entering = false;
    while (true) {
      const Hit h = trace(org, dir, kFar);
      const int medium = medium_of(media);
      if (!h.hit) {
        // After a diffuse bounce the sky (and the sun) came by next-event estimation.
        if (!sky_sampled) L += beta.cwiseProduct(environment(dir, !sun_seen_by_nee));
        break;
      }
      sky_sampled = false;
      if (medium >= 0) beta = beta.cwiseProduct(exp3(-sigma[medium] * h.t));
      const Vec3f p = org + h.t * dir;
      const bool diffuse = h.mesh < 0 || scene.materials[scene.meshes[h.mesh].material].kind == SurfaceKind::diffuse;
      if (diffuse) {
        sun_seen_by_nee = scatter_diffuse(h, p, org, dir, beta, L, rng);
        sky_sampled = true;
        last_mesh = -2;
        ++scatters;
      } else {
        const RenderMesh& mesh = scene.meshes[h.mesh];
        const bool entering = h.n.dot(dir) < 0;
        int from, to;
        std::vector<int> next_media = media;
        if (mesh.inside_medium != -2) {  // an exact single interface with its own two media
          from = entering ? mesh.outside_medium : mesh.inside_medium;
          to = entering ? mesh.inside_medium : mesh.outside_medium;
          next_media.clear();
          if (to >= 0) next_media.push_back(to);
        } else {
          // Embree can report one surface twice near an edge: drop a repeat of the last hit.
          if (h.mesh == last_mesh && entering == last_entering && h.t < 10 * eps) {
            org = p + eps * dir;
            if (++passes > 512) break;
            continue;
          }
          auto cross = [&next_media](int material, bool in) {
            if (in) {
              next_media.push_back(material);
            } else if (auto it = std::find(next_media.rbegin(), next_media.rend(), material); it != next_media.rend()) {
              next_media.erase(std::next(it).base());
            }
          };
          // A contact's other copy, at exactly this triangle and facing the other way: leave one
          // medium and enter the other here, or the path would refract into a gap between them.
          const int twin = twin_mesh[h.mesh][h.triangle];
          if (twin >= 0 && entering) cross(scene.meshes[twin].material, false);
          cross(mesh.material, entering);
          if (twin >= 0 && !entering) cross(scene.meshes[twin].material, true);
          from = medium;
          to = medium_of(next_media);
        }
        last_mesh = h.mesh;
        last_entering = entering;
        if (from == to || ior(from) == ior(to)) {
          // A lower-priority surface inside a higher-priority medium, or index-matched: pass.
          media = std::move(next_media);
          org = p + eps * dir;
          if (++passes > 512) break;
          continue;
        }
        const float n1 = ior(from), n2 = ior(to), eta = n1 / n2;
        const Vec3f nn = entering ? h.n : Vec3f(-h.n);  // faces the incoming ray
        const float cos_i = std::min(1.0f, -nn.dot(dir));
        const float sin2_t = eta * eta * std::max(0.0f, 1 - cos_i * cos_i);
        const float cos_t = sin2_t < 1 ? std::sqrt(1 - sin2_t) : 0.0f;
        const float F = sin2_t >= 1 ? 1.0f : fresnel(cos_i, cos_t, n1, n2);
        if (rng.uniform() < F) {
          dir = (dir + 2 * cos_i * nn).normalized();
          org = p + eps * nn;
        } else {
          dir = (eta * dir + (eta * cos_i - cos_t) * nn).normalized();
          org = p - eps * nn;
          media = std::move(next_media);
          eta_scale *= (n2 / n1) * (n2 / n1);
        }
        sun_seen_by_nee = false;
        ++scatters;
      }
      if (scatters >= options.max_depth) break;
      if (scatters > 3) {  // Russian roulette on throughput including the eta scale
        const float q = std::min(0.95f, (beta * eta_scale).maxCoeff());
        if (!(rng.uniform() < q)) break;
        beta /= q;
      }
    }
    return L;
  }
};

thread_local std::uint64_t PathTracer::Impl::rays_traced = 0;

PathTracer::PathTracer(const RenderScene& scene, const PathTracerOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.scene = scene;
  im.options = options;
  MENISCUS_CHECK(options.width > 0 && options.height > 0 && options.spp > 0, "path tracer: bad image size or spp");
  im.device = rtcNewDevice(nullptr);
  if (!im.device) throw std::runtime_error("Embree: cannot create a device");
  im.bvh = rtcNewScene(im.device);
  Vec3f lo = Vec3f::Constant(1e30f), hi = Vec3f::Constant(-1e30f);
  for (const RenderMesh& m : scene.meshes) {
    RTCGeometry g = rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), std::max<size_t>(1, m.positions.size())));
    for (size_t i = 0; i < m.positions.size(); ++i) {
      for (int k = 0; k < 3; ++k) v[3 * i + k] = m.positions[i][k];
      lo = lo.cwiseMin(m.positions[i]), hi = hi.cwiseMax(m.positions[i]);
    }
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), m.triangles.size()));
    for (size_t t = 0; t < m.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) idx[3 * t + k] = m.triangles[t][k];
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(im.bvh, g);  // ids follow mesh order
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(im.bvh);
  im.twin_mesh = coincident_copies(scene);
  if (lo.x() <= hi.x()) im.eps = 1e-5f * std::max(1e-3f, (hi - lo).norm());
  for (const RenderMaterial& m : scene.materials) {
    Vec3f s = Vec3f::Zero();
    if (std::isfinite(m.attenuation_distance) && m.attenuation_distance > 0) {
      for (int k = 0; k < 3; ++k) s[k] = -std::log(std::clamp(m.attenuation_color[k], 1e-6f, 1.0f)) / m.attenuation_distance;
    }
    im.sigma.push_back(s);
  }
  im.sun_dir = scene.environment.light_direction.normalized();
  const float half = 0.5f * scene.environment.sun_angle_deg * kPi / 180.0f;
  im.sun_cos = std::cos(half);
  im.sun_solid_angle = 2 * kPi * (1 - im.sun_cos);
}

PathTracer::~PathTracer() {
  if (impl_->bvh) rtcReleaseScene(impl_->bvh);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

RadianceImage PathTracer::render() const { return render(impl_->scene.camera); }

RadianceImage PathTracer::render(const Camera& camera) const { return render(camera, nullptr); }

RadianceImage PathTracer::render(const Camera& camera,
                                 const std::function<void(const RadianceImage&, int spp)>& on_pass) const {
  const Impl& im = *impl_;
  const int w = im.options.width, h = im.options.height, spp = im.options.spp;
  RadianceImage out{w, h, std::vector<Vec3f>(size_t(w) * h, Vec3f::Zero())};
  std::vector<Vec3f> sum(out.pixels.size(), Vec3f::Zero());
  const Vec3f f = (camera.look_at - camera.position).normalized();
  const Vec3f s = f.cross(camera.up).normalized(), u = s.cross(f);
  const float tan_half = std::tan(0.5f * camera.fov_deg * kPi / 180.0f), aspect = float(w) / float(h);
  std::atomic<std::uint64_t> rays{0};
  // Each pixel adds its samples in index order whatever the passes, so the result does not
  // depend on them (nor on the thread count: every sample has its own seed).
  for (int done = 0; done < spp;) {
    const int target = on_pass ? std::min(spp, std::max(1, 2 * done)) : spp;
    tbb::parallel_for(tbb::blocked_range2d<int>(0, h, 16, 0, w, 16), [&](const tbb::blocked_range2d<int>& r) {
      const std::uint64_t before = Impl::rays_traced;
      for (int y = r.rows().begin(); y != r.rows().end(); ++y) {
        for (int x = r.cols().begin(); x != r.cols().end(); ++x) {
          const std::uint64_t pixel = std::uint64_t(y) * w + x;
          for (int k = done; k < target; ++k) {
            Rng rng(mix64(im.options.seed * 0x9e3779b97f4a7c15ULL + pixel), std::uint64_t(k));
            const float px = (2 * (x + rng.uniform()) / w - 1) * tan_half * aspect;
            const float py = (1 - 2 * (y + rng.uniform()) / h) * tan_half;
            sum[pixel] += im.radiance(camera.position, (f + px * s + py * u).normalized(), rng);
          }
          out.pixels[pixel] = sum[pixel] / float(target);
        }
      }
      rays += Impl::rays_traced - before;
    });
    done = target;
    out.rays = rays;
    if (on_pass) on_pass(out, done);
  }
  return out;
}

Image tone_map(const RadianceImage& in, float exposure) {
  Image img(in.width, in.height);
  auto encode = [](float v) {
    v = std::clamp(v, 0.0f, 1.0f);
    v = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
    return static_cast<std::uint8_t>(std::lround(255 * v));
  };
  for (size_t i = 0; i < in.pixels.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const float x = std::max(0.0f, in.pixels[i][c] * exposure);
      img.rgb[3 * i + c] = encode((x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f));
    }
  }
  return img;
}

}  // namespace meniscus::render
