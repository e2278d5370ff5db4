// A small writer of our own for the glTF we need: assimp 5.2's exporter writes neither
// KHR_materials_volume nor custom vertex attributes. Layout: one buffer, one buffer view per
// accessor, the JSON and BIN chunks of a .glb each padded to 4 bytes.
#include "pipeline/gltf_writer.hpp"

#include <Eigen/Geometry>
#include <bit>
#include <cmath>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>

namespace meniscus::pipeline {
namespace {

using nlohmann::json;

static_assert(std::endian::native == std::endian::little, "glTF buffers are little-endian");

constexpr int kFloat = 5126, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

class GlbBuilder {
 public:
  json doc;
  std::vector<std::uint8_t> bin;

  // Appends `bytes` as a new buffer view and returns the accessor over it.
  int accessor(const void* bytes, size_t size, int target, int component, int count, const char* type) {
    while (bin.size() % 4) bin.push_back(0);
    const size_t offset = bin.size();
    bin.resize(offset + size);
    std::memcpy(bin.data() + offset, bytes, size);
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}, {"target", target}});
    doc["accessors"].push_back({{"bufferView", doc["bufferViews"].size() - 1},
                                {"componentType", component}, {"count", count}, {"type", type}});
    return static_cast<int>(doc["accessors"].size() - 1);
  }

  int vec3_accessor(const std::vector<Vec3>& v, bool bounds) {
    std::vector<float> f;
    f.reserve(3 * v.size());
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
    for (const auto& p : v) {
      const Eigen::Vector3f q = p.cast<float>();
      f.insert(f.end(), {q.x(), q.y(), q.z()});
      lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    }
    const int a = accessor(f.data(), f.size() * sizeof(float), kArrayBuffer, kFloat, static_cast<int>(v.size()), "VEC3");
    if (bounds && !v.empty()) {  // required for POSITION
      doc["accessors"][a]["min"] = {lo.x(), lo.y(), lo.z()};
      doc["accessors"][a]["max"] = {hi.x(), hi.y(), hi.z()};
    }
    return a;
  }
};

json material_json(const MaterialDesc& m, double thickness) {
  json j = {{"name", m.name}};
  if (m.surface == render::SurfaceKind::diffuse) {
    j["pbrMetallicRoughness"] = {{"baseColorFactor", {m.albedo.x(), m.albedo.y(), m.albedo.z(), 1.0}},
                                 {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}};
    return j;
  }
  // A clear dielectric: its colour comes from absorption, as in meniscus's path tracer.
  j["pbrMetallicRoughness"] = {{"baseColorFactor", {1.0, 1.0, 1.0, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.0}};
  j["extensions"]["KHR_materials_ior"] = {{"ior", m.ior}};
  j["extensions"]["KHR_materials_transmission"] = {{"transmissionFactor", 1.0}};
  json volume = {{"thicknessFactor", thickness}};
  if (m.attenuation_distance > 0) {
    volume["attenuationDistance"] = m.attenuation_distance;
    volume["attenuationColor"] = {m.attenuation_color.x(), m.attenuation_color.y(), m.attenuation_color.z()};
  }
  j["extensions"]["KHR_materials_volume"] = volume;
  return j;
}

// The camera node: glTF cameras look down their local -z with +y up.
json camera_node(const render::Camera& c) {
  const Vec3 eye = c.position.cast<double>(), forward = (c.look_at - c.position).cast<double>().normalized();
  const Vec3 right = forward.cross(c.up.cast<double>()).normalized(), up = right.cross(forward);
  Eigen::Matrix3d r;
  r.col(0) = right, r.col(1) = up, r.col(2) = -forward;
  const Eigen::Quaterniond q(r);
  return {{"name", "camera"}, {"camera", 0}, {"translation", {eye.x(), eye.y(), eye.z()}},
          {"rotation", {q.x(), q.y(), q.z(), q.w()}}};
}

}  // namespace

std::vector<std::uint8_t> encode_glb(const SceneDesc& scene, const std::vector<ExportMesh>& meshes,
                                     const std::vector<MaterialDesc>& materials) {
  GlbBuilder b;
  b.doc["asset"] = {{"version", "2.0"}, {"generator", "meniscus"}};
  b.doc["extensionsUsed"] = {"KHR_materials_ior", "KHR_materials_transmission", "KHR_materials_volume"};
  b.doc["scene"] = 0;
  json nodes = json::array();
  std::map<int, int> material_index;  // scene material -> glTF material
  for (const auto& m : meshes) {
    if (m.triangles.empty()) continue;  // glTF accessors may not be empty
    json attributes = {{"POSITION", b.vec3_accessor(m.positions, true)}};
    if (!m.normals.empty()) {
      std::vector<Vec3> n = m.normals;
      for (auto& v : n) if (v.squaredNorm() == 0) v = Vec3::UnitY();  // glTF wants unit normals
      attributes["NORMAL"] = b.vec3_accessor(n, false);
    }
    if (!m.velocities.empty()) attributes["_VELOCITY"] = b.vec3_accessor(m.velocities, false);
    std::vector<std::uint32_t> indices;
    indices.reserve(3 * m.triangles.size());
    for (const auto& t : m.triangles) {
      for (int k = 0; k < 3; ++k) indices.push_back(static_cast<std::uint32_t>(t[k]));
    }
    const int ind = b.accessor(indices.data(), indices.size() * 4, kElementArrayBuffer, kUnsignedInt,
                               static_cast<int>(indices.size()), "SCALAR");
    if (!material_index.count(m.material)) {
      Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
      for (const auto& p : m.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
      const double thickness = m.positions.empty() ? 0.0 : (hi - lo).minCoeff();
      material_index[m.material] = static_cast<int>(b.doc["materials"].size());
      b.doc["materials"].push_back(material_json(materials[m.material], thickness));
    }
    b.doc["meshes"].push_back({{"name", m.name},
                               {"primitives", {{{"attributes", attributes}, {"indices", ind},
                                                {"material", material_index[m.material]}, {"mode", 4}}}}});
    nodes.push_back({{"name", m.name}, {"mesh", b.doc["meshes"].size() - 1}});
  }
  const auto& ro = scene.output.render_options;
  b.doc["cameras"] = {{{"type", "perspective"},
                       {"perspective", {{"yfov", scene.camera.fov_deg * M_PI / 180.0},
                                        {"aspectRatio", double(ro.width) / ro.height}, {"znear", 0.01}}}}};
  nodes.push_back(camera_node(scene.camera));
  json roots = json::array();
  for (size_t i = 0; i < nodes.size(); ++i) roots.push_back(i);
  b.doc["nodes"] = nodes;
  b.doc["scenes"] = {{{"name", scene.name}, {"nodes", roots}}};
  while (b.bin.size() % 4) b.bin.push_back(0);
  b.doc["buffers"] = {{{"byteLength", b.bin.size()}}};

  std::string text = b.doc.dump();
  while (text.size() % 4) text.push_back(' ');
  std::vector<std::uint8_t> out;
  auto put32 = [&out](std::uint32_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
  };
  put32(0x46546C67u);  // "glTF"
  put32(2);
  put32(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + b.bin.size()));
  put32(static_cast<std::uint32_t>(text.size()));
  put32(0x4E4F534Au);  // "JSON"
  out.insert(out.end(), text.begin(), text.end());
  put32(static_cast<std::uint32_t>(b.bin.size()));
  put32(0x004E4942u);  // "BIN\0"
  out.insert(out.end(), b.bin.begin(), b.bin.end());
  return out;
}

}  // namespace meniscus::pipeline
