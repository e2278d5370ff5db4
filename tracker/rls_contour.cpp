// RLS contouring: vertices on h-cell edges whose end codes differ, at t = d_a / (d_a + d_b)
// (Eq. 16 with d_R), shared by the cells around each edge so every region mesh is closed.
#include "tracker/rls_contour.hpp"

#include <algorithm>
#include <unordered_map>

#include "tracker/marching_cubes.hpp"

namespace meniscus::tracker {

constexpr double kMinT = 1e-3;  // smallest fraction of a cell edge between a vertex and a node

std::vector<RegionMesh> contour_regions(const RegionalLevelSet& rls) {
  const Srg& g = rls.grid();
  const auto& v = rls.values()[Srg::kFinest];
  const CubeTopology& topo = cube_topology();
  std::vector<RegionMesh> out(rls.region_count());
  std::vector<std::unordered_map<std::int64_t, int>> vertex_of(rls.region_count());
  for (int k = 0; k < rls.region_count(); ++k) {
    out[k].code = k;
    out[k].mesh.material = rls.region(k).material;
  }
  const std::int64_t n = g.node_count(Srg::kFinest);
  std::vector<std::array<std::int8_t, 3>> tris;
  for (int c = 0; c < g.cell_count(); ++c) {
    if (g.cell_level(c) != Srg::kFinest) continue;
    const Ijk cc = g.cell_coord(c);
    for (int z = 0; z < 4; ++z) {
      for (int y = 0; y < 4; ++y) {
        for (int x = 0; x < 4; ++x) {
          std::array<int, 8> node, code;
          bool mixed = false;
          for (int corner = 0; corner < 8; ++corner) {
            node[corner] = g.find_node(Srg::kFinest, {4 * cc[0] + x + (corner & 1), 4 * cc[1] + y + (corner >> 1 & 1),
                                                      4 * cc[2] + z + (corner >> 2 & 1)});
            code[corner] = v[node[corner]].code;
            mixed |= code[corner] != code[0];
          }
          if (!mixed) continue;
          std::array<std::int64_t, 12> key;
          for (int e = 0; e < 12; ++e) {
            const int a = node[topo.edge_corners[e][0]], b = node[topo.edge_corners[e][1]];
            key[e] = std::min(a, b) * n + std::max(a, b);
          }
          for (int first = 0; first < 8; ++first) {
            const int k = code[first];
            bool seen = k <= 0;  // contour each region code once per cell
            for (int q = 0; q < first && !seen; ++q) seen = code[q] == k;
            if (seen) continue;
            std::array<CubeLoop, 6> loops;
            const int count = contour_cube(code, k, loops);
            MaterialMesh& mesh = out[k].mesh;
            auto vertex = [&](int e) {
              auto [it, inserted] = vertex_of[k].try_emplace(key[e], static_cast<int>(mesh.positions.size()));
              if (inserted) {
                const int a = node[topo.edge_corners[e][0]], b = node[topo.edge_corners[e][1]];
                const double da = v[a].d, db = v[b].d;
                // Kept off the end nodes: a node exactly on the interface would collapse triangles.
                const double t = std::clamp(da + db > 0 ? da / (da + db) : 0.5, kMinT, 1.0 - kMinT);
                mesh.positions.push_back((1 - t) * g.node_position(Srg::kFinest, a) + t * g.node_position(Srg::kFinest, b));
              }
              return it->second;
            };
            for (int l = 0; l < count; ++l) {
              tris.clear();
              triangulate_loop(loops[l], key, tris);
              int centre = -1;
              if (loops[l].size > 4) {
                Vec3 sum = Vec3::Zero();
                for (int e : edges_by_key(loops[l], key)) sum += mesh.positions[vertex(e)];
                centre = static_cast<int>(mesh.positions.size());
                mesh.positions.push_back(sum / loops[l].size);
              }
              auto corner = [&](int e) { return e == kLoopCentre ? centre : vertex(e); };
              for (const auto& t : tris) mesh.triangles.push_back({corner(t[0]), corner(t[1]), corner(t[2])});
            }
          }
        }
      }
    }
  }
  out.erase(out.begin());  // the ether has no surface of its own
  return out;
}

}  // namespace meniscus::tracker
