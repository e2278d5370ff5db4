// Contacts are found by exact position, as the tracker keeps them (tracker/contact_twins).
#include "pipeline/export_interfaces.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <unordered_map>

#include "tracker/triangle_grid.hpp"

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

// The axis of the lattice edge p lies on (two of its coordinates on lattice planes), or -1.
int edge_axis(const Vec3& p, const Vec3& origin, double h) {
  int axis = -1, off = 0;
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - origin[a]) / h;
    if (std::abs(u - std::round(u)) > 1e-6) axis = a, ++off;
  }
  return off == 1 ? axis : -1;
}

// The solid's triangle nearest to p within reach, and p's signed distance outside it.
struct WallPoint {
  int solid = -1;
  Vec3 point, normal;  // on the wall; the wall's outward normal there
  double outside = 0;
};

class Walls {
 public:
  Walls(const std::vector<ExportMesh>& solids, double reach) : solids_(solids), reach_(reach) {
    for (const auto& s : solids) grids_.emplace_back(s.positions, s.triangles, std::max(reach, 1e-9));
  }
  WallPoint at(const Vec3& p) const {
    WallPoint best;
    double best_d = INFINITY;
    for (size_t s = 0; s < solids_.size(); ++s) {
      const auto n = grids_[s].nearest(p, reach_);
      if (n.triangle < 0 || n.distance >= best_d) continue;
      const auto& t = solids_[s].triangles[n.triangle];
      const auto& x = solids_[s].positions;
      Vec3 normal = (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]);
      if (normal.squaredNorm() == 0) continue;  // a degenerate wall triangle has no side
      normal.normalize();
      best = {static_cast<int>(s), n.point, normal, (p - n.point).dot(normal)};
      best_d = n.distance;
    }
    return best;
  }

 private:
  const std::vector<ExportMesh>& solids_;
  double reach_;
  std::vector<tracker::TriangleGrid> grids_;
};

bool segment_crosses(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  if (dp * dq >= 0) return false;
  const Vec3 x = p + (q - p) * (dp / (dp - dq));
  const double s1 = n.dot((b - a).cross(x - a)), s2 = n.dot((c - b).cross(x - b)), s3 = n.dot((a - c).cross(x - c));
  return (s1 > 0 && s2 > 0 && s3 > 0) || (s1 < 0 && s2 < 0 && s3 < 0);
}

bool triangles_cross(const ExportMesh& m, const std::array<int, 3>& a, const std::array<int, 3>& b) {
  const auto& x = m.positions;
  for (int k = 0; k < 3; ++k) {
    if (segment_crosses(x[a[k]], x[a[(k + 1) % 3]], x[b[0]], x[b[1]], x[b[2]])) return true;
    if (segment_crosses(x[b[k]], x[b[(k + 1) % 3]], x[a[0]], x[a[1]], x[a[2]])) return true;
  }
  return false;
}

// Calls f(a, b) for every pair of triangles of m that cross, share no vertex, and of which a
// has a moved vertex (b may too: then the pair may come twice).
template <typename F>
void for_each_crossing(const ExportMesh& m, const std::vector<bool>& moved, double cell, F&& f) {
  const tracker::TriangleGrid grid(m.positions, m.triangles, cell);
  for (size_t a = 0; a < m.triangles.size(); ++a) {
    const auto& ta = m.triangles[a];
    if (!(moved[ta[0]] || moved[ta[1]] || moved[ta[2]])) continue;
    const Vec3 c = (m.positions[ta[0]] + m.positions[ta[1]] + m.positions[ta[2]]) / 3.0;
    double r = 0;
    for (int v : ta) r = std::max(r, (m.positions[v] - c).norm());
    for (int b : grid.near(c, r)) {
      const auto& tb = m.triangles[b];
      bool shared = false;
      for (int v : ta) shared = shared || std::count(tb.begin(), tb.end(), v);
      if (!shared && triangles_cross(m, ta, tb)) f(static_cast<int>(a), b);
    }
  }
}

}  // namespace

long count_crossings(const ExportMesh& m, const std::vector<bool>& moved, double cell) {
  long n = 0;
  for_each_crossing(m, moved, cell, [&n](int, int) { ++n; });
  return n;
}

int undo_crossings(std::vector<ExportMesh>& meshes, const std::vector<ExportMesh>& before, double cell) {
  int undone = 0;
  for (size_t i = 0; i < meshes.size(); ++i) {
    ExportMesh& m = meshes[i];
    std::vector<bool> moved(m.positions.size());
    for (size_t v = 0; v < moved.size(); ++v) moved[v] = m.positions[v] != before[i].positions[v];
    // Crossings the unmoved mesh had already are not the offsets' to undo.
    const long had = count_crossings(before[i], moved, cell);
    for (int round = 0; round < 8; ++round) {
      std::vector<int> back;
      for_each_crossing(m, moved, cell, [&](int a, int b) {
        for (int t : {a, b}) {
          for (int v : m.triangles[t]) {
            if (moved[v]) back.push_back(v);
          }
        }
      });
      if (back.empty() || count_crossings(m, moved, cell) <= had) break;
      for (int v : back) {
        if (!moved[v]) continue;
        m.positions[v] = before[i].positions[v];
        moved[v] = false;
        ++undone;
      }
    }
  }
  return undone;
}

OffsetReport apply_offsets(std::vector<ExportMesh>& meshes, const std::vector<ExportMesh>& solids, double distance,
                           double reach, double cell) {
  const std::vector<ExportMesh> before = meshes;
  OffsetReport r;
  r.contacts = offset_contacts(meshes, distance);  // first: it finds contacts by the copies' exact positions
  r.walls = offset_against_solids(meshes, solids, distance, reach);
  r.undone = undo_crossings(meshes, before, cell);
  return r;
}

std::vector<std::vector<int>> solid_neighbours(const std::vector<ExportMesh>& meshes,
                                               const std::vector<ExportMesh>& solids, double reach) {
  std::vector<std::vector<int>> out(meshes.size());
  const Walls walls(solids, reach);
  for (size_t i = 0; i < meshes.size(); ++i) {
    out[i].resize(meshes[i].positions.size());
    for (size_t v = 0; v < out[i].size(); ++v) out[i][v] = walls.at(meshes[i].positions[v]).solid;
  }
  return out;
}

OffsetStats offset_against_solids(std::vector<ExportMesh>& meshes, const std::vector<ExportMesh>& solids,
                                  double distance, double reach) {
  OffsetStats stats;
  const Walls walls(solids, reach);
  for (auto& m : meshes) {
    std::vector<std::vector<int>> around(m.positions.size());
    for (size_t t = 0; t < m.triangles.size(); ++t) {
      for (int v : m.triangles[t]) around[v].push_back(static_cast<int>(t));
    }
    auto normal_of = [&m](int t) {
      const auto& tri = m.triangles[t];
      return Vec3((m.positions[tri[1]] - m.positions[tri[0]]).cross(m.positions[tri[2]] - m.positions[tri[0]]));
    };
    for (size_t v = 0; v < m.positions.size(); ++v) {
      const WallPoint w = walls.at(m.positions[v]);
      if (w.solid < 0) continue;
      ++stats.contact_vertices;
      const Vec3 from = m.positions[v];
      const Vec3 step = (w.point - w.normal * distance) - from;
      std::vector<Vec3> before;
      for (int t : around[v]) before.push_back(normal_of(t));
      bool moved = false;
      for (double f = 1.0; f > 0.05 && !moved; f *= 0.5) {
        m.positions[v] = from + f * step;
        moved = true;
        for (size_t k = 0; k < around[v].size() && moved; ++k) moved = normal_of(around[v][k]).dot(before[k]) > 0;
        if (moved && f < 1.0) ++stats.limited_vertices;
      }
      if (!moved) m.positions[v] = from, ++stats.limited_vertices;
    }
  }
  return stats;
}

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
      const Vec3 n = normal[v] / len;
      const bool from_rls = m.rls_first_vertex >= 0 && static_cast<int>(v) >= m.rls_first_vertex;
      const int axis = from_rls ? edge_axis(m.positions[v], m.rls_origin, m.rls_h) : -1;
      if (axis >= 0 && std::abs(n[axis]) > 0.3) {
        // Along the edge: the move's part along n is distance / 2.
        const double u = (m.positions[v][axis] - m.rls_origin[axis]) / m.rls_h;
        const double room = 0.5 * m.rls_h * std::min(u - std::floor(u), std::ceil(u) - u);
        double step = 0.5 * distance / std::abs(n[axis]);
        if (step > room || -step > room) step = std::copysign(room, step), ++stats.limited_vertices;
        m.positions[v][axis] += std::copysign(step, step * n[axis]);
        continue;
      }
      double step = 0.5 * distance;
      if (std::abs(step) > 0.25 * shortest[v]) {
        step = std::copysign(0.25 * shortest[v], step);
        ++stats.limited_vertices;
      }
      m.positions[v] += step * n;
    }
  }
  return stats;
}

std::vector<InterfaceMesh> interface_meshes(const std::vector<ExportMesh>& meshes, const std::string& air_name,
                                            const std::vector<ExportMesh>& solids, double reach) {
  const auto neighbours = contact_neighbours(meshes);
  const auto walls = solid_neighbours(meshes, solids, reach);
  const int n = static_cast<int>(meshes.size());
  // (mesh, neighbour) -> triangles; neighbour: another mesh, n + s for solid s, -1 the air.
  std::map<std::pair<int, int>, std::vector<int>> pieces;
  for (int i = 0; i < n; ++i) {
    for (size_t t = 0; t < meshes[i].triangles.size(); ++t) {
      int j = neighbours[i][t];
      const auto& tri = meshes[i].triangles[t];
      if (j < 0 && walls[i][tri[0]] >= 0 && walls[i][tri[0]] == walls[i][tri[1]] && walls[i][tri[0]] == walls[i][tri[2]]) {
        j = n + walls[i][tri[0]];
      }
      if (j < 0 || i < j) pieces[{i, j}].push_back(int(t));  // a contact once, from the lower mesh
    }
  }
  std::vector<InterfaceMesh> out;
  for (const auto& [pair, tris] : pieces) {
    const ExportMesh& src = meshes[pair.first];
    InterfaceMesh im;
    im.inside = src.material;
    const ExportMesh* other = pair.second < 0 ? nullptr : pair.second < n ? &meshes[pair.second] : &solids[pair.second - n];
    im.outside = other ? other->material : -1;
    im.mesh.material = src.material;
    im.mesh.name = src.name + "__" + (other ? other->name : air_name);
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
