// Contacts are found by exact position, as the tracker keeps them (tracker/contact_twins).
#include "pipeline/export_interfaces.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <unordered_map>

namespace meniscus::pipeline {
namespace {

// A triangle's three positions, sorted, as a hashable key (bitwise: copies are exact).
struct TriKey {
  std::array<double, 9> c;
  bool operator==(const TriKey& o) const { return std::memcmp(c.data(), o.c.data(), sizeof c) == 0; }
};
struct TriKeyHash {
  size_t operator()(const TriKey& k) const {
    size_t h = 1469598103934665603ull;
    const auto* b = reinterpret_cast<const unsigned char*>(k.c.data());
    for (size_t i = 0; i < sizeof k.c; ++i) h = (h ^ b[i]) * 1099511628211ull;
    return h;
  }
};

TriKey key_of(const ExportMesh& m, const std::array<int, 3>& t) {
  std::array<Vec3, 3> p{m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]};
  std::sort(p.begin(), p.end(), [](const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  TriKey k;
  for (int i = 0; i < 3; ++i) {
    for (int a = 0; a < 3; ++a) k.c[3 * i + a] = p[i][a];
  }
  return k;
}

}  // namespace

std::vector<std::vector<int>> contact_neighbours(const std::vector<ExportMesh>& meshes) {
  std::vector<std::vector<int>> out(meshes.size());
  std::unordered_map<TriKey, std::pair<int, int>, TriKeyHash> seen;  // key -> (mesh, triangle)
  for (size_t i = 0; i < meshes.size(); ++i) {
    out[i].assign(meshes[i].triangles.size(), -1);
    for (size_t t = 0; t < meshes[i].triangles.size(); ++t) {
      const auto [it, fresh] = seen.try_emplace(key_of(meshes[i], meshes[i].triangles[t]), int(i), int(t));
      if (!fresh && it->second.first != int(i) && out[it->second.first][it->second.second] < 0) {
        out[i][t] = it->second.first;
        out[it->second.first][it->second.second] = int(i);
      }
    }
  }
  return out;
}

OffsetStats offset_contacts(std::vector<ExportMesh>& meshes, double distance) {
  OffsetStats stats;
  const auto neighbours = contact_neighbours(meshes);
  for (size_t i = 0; i < meshes.size(); ++i) {
    ExportMesh& m = meshes[i];
    std::vector<Vec3> normal(m.positions.size(), Vec3::Zero());
    std::vector<double> shortest(m.positions.size(), INFINITY);
    for (size_t t = 0; t < m.triangles.size(); ++t) {
      const auto& tri = m.triangles[t];
      for (int k = 0; k < 3; ++k) {
        const double e = (m.positions[tri[k]] - m.positions[tri[(k + 1) % 3]]).norm();
        shortest[tri[k]] = std::min(shortest[tri[k]], e);
        shortest[tri[(k + 1) % 3]] = std::min(shortest[tri[(k + 1) % 3]], e);
      }
      if (neighbours[i][t] < 0) continue;
      const Vec3 c = (m.positions[tri[1]] - m.positions[tri[0]]).cross(m.positions[tri[2]] - m.positions[tri[0]]);
      for (int k = 0; k < 3; ++k) normal[tri[k]] += c;
    }
    // Moved after all normals are taken, so that the normals see the unmoved surface.
    for (size_t v = 0; v < m.positions.size(); ++v) {
      const double len = normal[v].norm();
      if (len == 0) continue;
      ++stats.contact_vertices;
      double step = 0.5 * distance;
      if (std::abs(step) > 0.25 * shortest[v]) {
        step = std::copysign(0.25 * shortest[v], step);
        ++stats.limited_vertices;
      }
      m.positions[v] += step * normal[v] / len;
    }
  }
  return stats;
}

std::vector<InterfaceMesh> interface_meshes(const std::vector<ExportMesh>& meshes, const std::string& air_name) {
  const auto neighbours = contact_neighbours(meshes);
  std::map<std::pair<int, int>, std::vector<int>> pieces;  // (mesh, neighbour mesh or -1) -> triangles
  for (size_t i = 0; i < meshes.size(); ++i) {
    for (size_t t = 0; t < meshes[i].triangles.size(); ++t) {
      const int j = neighbours[i][t];
      if (j < 0 || int(i) < j) pieces[{int(i), j}].push_back(int(t));  // a contact once, from the lower mesh
    }
  }
  std::vector<InterfaceMesh> out;
  for (const auto& [pair, tris] : pieces) {
    const ExportMesh& src = meshes[pair.first];
    InterfaceMesh im;
    im.inside = src.material;
    im.outside = pair.second < 0 ? -1 : meshes[pair.second].material;
    im.mesh.material = src.material;
    im.mesh.name = src.name + "__" + (pair.second < 0 ? air_name : meshes[pair.second].name);
    std::vector<int> index(src.positions.size(), -1);
    for (int t : tris) {
      std::array<int, 3> tri;
      for (int k = 0; k < 3; ++k) {
        int& n = index[src.triangles[t][k]];
        if (n < 0) {
          n = static_cast<int>(im.mesh.positions.size());
          im.mesh.positions.push_back(src.positions[src.triangles[t][k]]);
          if (!src.normals.empty()) im.mesh.normals.push_back(src.normals[src.triangles[t][k]]);
          if (!src.velocities.empty()) im.mesh.velocities.push_back(src.velocities[src.triangles[t][k]]);
        }
        tri[k] = n;
      }
      im.mesh.triangles.push_back(tri);
    }
    out.push_back(std::move(im));
  }
  return out;
}

}  // namespace meniscus::pipeline
