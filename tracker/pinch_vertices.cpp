// Singular-vertex pinch (paper §7): a vertex where two sheets of one material touch at a point
// has several fans; each fan but the first gets its own copy of the vertex.
#include "tracker/mesh_connectivity.hpp"
#include "tracker/mesh_quality.hpp"

namespace meniscus::tracker {

int pinch_singular_vertices(SurfaceMesh& mesh) {
  const MeshConnectivity conn(mesh);
  const auto& tris = mesh.triangles();
  SurfaceMesh out;
  for (int v = 0; v < mesh.vertex_count(); ++v) out.add_vertex(mesh.positions()[v], mesh.vertex_materials()[v]);
  std::vector<std::array<int, 3>> tv(tris.size());
  for (int t = 0; t < mesh.triangle_count(); ++t) tv[t] = tris[t].v;
  int added = 0;
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const std::vector<std::vector<int>> fans = conn.fans(v);
    // The first fan keeps v; every other fan gets a copy of it.
    for (size_t f = 1; f < fans.size(); ++f) {
      const int copy = out.add_vertex(mesh.positions()[v], mesh.vertex_materials()[v]);
      ++added;
      for (int t : fans[f]) {
        for (int& x : tv[t]) {
          if (x == v) x = copy;
        }
      }
    }
  }
  for (int t = 0; t < mesh.triangle_count(); ++t) out.add_triangle(tv[t][0], tv[t][1], tv[t][2], tris[t].material);
  mesh = std::move(out);
  return added;
}

}  // namespace meniscus::tracker
