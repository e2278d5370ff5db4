// Icosphere by midpoint subdivision of an icosahedron, and lattice-subdivided boxes.
#include "tracker/primitive_meshes.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "base/check.hpp"
#include "base/edge_key.hpp"

namespace meniscus::tracker {

SurfaceMesh make_icosphere(const Vec3& center, double radius, double target_edge, MaterialId m) {
  MENISCUS_CHECK(radius > 0 && target_edge > 0, "icosphere needs positive radius and edge");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& q : p) q.normalize();
  std::vector<std::array<int, 3>> f = {
      {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  // Edge of the unit icosahedron is about 1.0515; each level halves it.
  const double base_edge = radius * (p[0] - p[11]).norm();
  int levels = static_cast<int>(std::ceil(std::log2(std::max(1.0, base_edge / target_edge))));
  levels = std::clamp(levels, 1, 7);
  for (int l = 0; l < levels; ++l) {
    std::unordered_map<std::uint64_t, int> mid;
    auto midpoint = [&](int a, int b) {
      auto [it, inserted] = mid.try_emplace(edge_key(a, b), static_cast<int>(p.size()));
      if (inserted) p.push_back((p[a] + p[b]).normalized());
      return it->second;
    };
    std::vector<std::array<int, 3>> g;
    g.reserve(4 * f.size());
    for (const auto& tri : f) {
      int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f = std::move(g);
  }
  SurfaceMesh mesh;
  for (const Vec3& q : p) mesh.add_vertex(center + radius * q, m);
  for (const auto& tri : f) mesh.add_triangle(tri[0], tri[1], tri[2], m);
  return mesh;
}

SurfaceMesh make_box(const Vec3& min, const Vec3& max, double target_edge, MaterialId m) {
  MENISCUS_CHECK((max - min).minCoeff() > 0 && target_edge > 0, "box needs positive extent");
  std::array<int, 3> n;
  for (int a = 0; a < 3; ++a) {
    n[a] = std::max(1, static_cast<int>(std::ceil((max[a] - min[a]) / target_edge)));
  }
  SurfaceMesh mesh;
  // Lattice points on the surface, created once each so that faces share their borders.
  std::unordered_map<long long, int> index;
  auto vertex = [&](std::array<int, 3> ijk) {
    const long long key = (static_cast<long long>(ijk[0]) * (n[1] + 1) + ijk[1]) * (n[2] + 1) + ijk[2];
    auto [it, inserted] = index.try_emplace(key, mesh.vertex_count());
    if (inserted) {
      Vec3 q;
      for (int a = 0; a < 3; ++a) {
        q[a] = ijk[a] == n[a] ? max[a] : min[a] + (max[a] - min[a]) * ijk[a] / n[a];
      }
      mesh.add_vertex(q, m);
    }
    return it->second;
  };
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, w = (a + 2) % 3;  // e_u x e_w = e_a
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < n[u]; ++i) {
        for (int j = 0; j < n[w]; ++j) {
          std::array<int, 4> q;
          const int corners[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
          for (int c = 0; c < 4; ++c) {
            std::array<int, 3> ijk;
            ijk[a] = side ? n[a] : 0;
            ijk[u] = corners[c][0];
            ijk[w] = corners[c][1];
            q[c] = vertex(ijk);
          }
          if (side == 0) std::swap(q[1], q[3]);  // the -e_a face turns the other way
          mesh.add_triangle(q[0], q[1], q[2], m);
          mesh.add_triangle(q[0], q[2], q[3], m);
        }
      }
    }
  }
  return mesh;
}

SurfaceMesh make_lathe(const Vec3& base, const std::vector<std::array<double, 2>>& profile, int segments,
                       MaterialId m) {
  MENISCUS_CHECK(profile.size() >= 3 && segments >= 3, "lathe needs a closed profile and segments");
  SurfaceMesh mesh;
  const double two_pi = 2.0 * std::acos(-1.0);
  std::vector<std::vector<int>> ring(profile.size());
  for (size_t i = 0; i < profile.size(); ++i) {
    const double r = profile[i][0], y = profile[i][1];
    const int n = r > 0 ? segments : 1;
    for (int j = 0; j < n; ++j) {
      const double a = two_pi * j / segments;
      ring[i].push_back(mesh.add_vertex(base + Vec3(r * std::cos(a), y, -r * std::sin(a)), m));
    }
  }
  auto at = [&](size_t i, int j) { return ring[i].size() == 1 ? ring[i][0] : ring[i][j % segments]; };
  for (size_t i = 0; i < profile.size(); ++i) {
    const size_t k = (i + 1) % profile.size();
    if (ring[i].size() == 1 && ring[k].size() == 1) continue;  // along the axis: no surface
    for (int j = 0; j < segments; ++j) {
      if (ring[i].size() > 1) mesh.add_triangle(at(i, j), at(i, j + 1), at(k, j), m);
      if (ring[k].size() > 1) mesh.add_triangle(at(i, j + 1), at(k, j + 1), at(k, j), m);
    }
  }
  if (enclosed_volume(mesh.positions(), mesh.material_mesh(m).triangles) < 0) {
    SurfaceMesh flipped;
    flipped.append(mesh, true);
    return flipped;
  }
  return mesh;
}

}  // namespace meniscus::tracker
