// Our own PLY writer: assimp's exporter cannot write per-vertex properties beyond its own.
#include "pipeline/ply_writer.hpp"

#include <bit>
#include <cstring>
#include <string>

namespace meniscus::pipeline {
namespace {

static_assert(std::endian::native == std::endian::little, "the PLY writer copies little-endian values as they are");

template <typename T>
void put(std::vector<std::uint8_t>& out, T value) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.insert(out.end(), bytes, bytes + sizeof(T));
}

void put_vec(std::vector<std::uint8_t>& out, const Vec3& v) {
  for (int k = 0; k < 3; ++k) put(out, static_cast<float>(v[k]));
}

}  // namespace

std::vector<std::uint8_t> encode_ply(const ExportMesh& mesh, const std::vector<std::string>& comments) {
  const bool normals = !mesh.normals.empty(), velocities = !mesh.velocities.empty();
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment meniscus\n";
  for (const auto& c : comments) header += "comment " + c + "\n";
  header += "element vertex " + std::to_string(mesh.positions.size()) + "\n";
  header += "property float x\nproperty float y\nproperty float z\n";
  if (normals) header += "property float nx\nproperty float ny\nproperty float nz\n";
  if (velocities) header += "property float vx\nproperty float vy\nproperty float vz\n";
  header += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  header += "property list uchar int vertex_indices\nend_header\n";
  std::vector<std::uint8_t> out(header.begin(), header.end());
  const size_t per_vertex = 12 * (1 + normals + velocities);
  out.reserve(out.size() + mesh.positions.size() * per_vertex + mesh.triangles.size() * 13);
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    put_vec(out, mesh.positions[i]);
    if (normals) put_vec(out, mesh.normals[i]);
    if (velocities) put_vec(out, mesh.velocities[i]);
  }
  for (const auto& t : mesh.triangles) {
    put(out, std::uint8_t{3});
    for (int k = 0; k < 3; ++k) put(out, static_cast<std::int32_t>(t[k]));
  }
  return out;
}

std::vector<std::uint8_t> encode_particle_ply(const std::vector<tracker::Particle>& particles, UpAxis up) {
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment meniscus particles\n";
  header += "element vertex " + std::to_string(particles.size()) + "\n";
  header += "property float x\nproperty float y\nproperty float z\nproperty float radius\n";
  header += "property float vx\nproperty float vy\nproperty float vz\nend_header\n";
  std::vector<std::uint8_t> out(header.begin(), header.end());
  out.reserve(out.size() + particles.size() * 28);
  for (const tracker::Particle& p : particles) {
    put_vec(out, to_up_axis(p.position, up));
    put(out, static_cast<float>(p.radius));
    put_vec(out, to_up_axis(p.velocity, up));
  }
  return out;
}

}  // namespace meniscus::pipeline
