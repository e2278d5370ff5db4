// Validation of the multi-material mesh: per material, the closed-manifold check of the
// connectivity layer at every vertex, and component volumes (Eq. 1).
#include "tracker/mesh_validate.hpp"

#include <numeric>
#include <sstream>

#include "tracker/mesh_connectivity.hpp"

namespace meniscus::tracker {
namespace {

MaterialReport check_material(const MaterialMesh& m) {
  MaterialReport r;
  r.material = m.material;
  r.triangles = static_cast<int>(m.triangles.size());
  r.volume = enclosed_volume(m.positions, m.triangles);
  const MeshConnectivity conn(static_cast<int>(m.positions.size()), m.triangles);
  std::vector<int> all(m.positions.size());
  std::iota(all.begin(), all.end(), 0);
  const ManifoldDefects d = validate_around(conn, m.positions, all);
  r.degenerate_triangles = d.degenerate_triangles;
  r.boundary_edges = d.boundary_edges;
  r.nonmanifold_edges = d.nonmanifold_edges;
  r.misoriented_edges = d.misoriented_edges;
  r.nonmanifold_vertices = d.nonmanifold_vertices;
  // Component volumes, components (joined across edges) numbered by their first triangle.
  const std::vector<int> comp = triangle_components(conn);
  std::vector<std::vector<std::array<int, 3>>> comps;
  for (int t = 0; t < r.triangles; ++t) {
    if (comp[t] >= static_cast<int>(comps.size())) comps.resize(comp[t] + 1);
    comps[comp[t]].push_back(m.triangles[t]);
  }
  for (const auto& c : comps) r.component_volumes.push_back(enclosed_volume(m.positions, c));
  return r;
}

}  // namespace

bool MeshReport::ok() const { return first_defect().empty(); }

const MaterialReport* MeshReport::find(MaterialId m) const {
  for (const auto& r : materials) {
    if (r.material == m) return &r;
  }
  return nullptr;
}

std::string MeshReport::first_defect() const {
  std::ostringstream s;
  if (mixed_triangles > 0) {
    s << mixed_triangles << " triangles reference vertices of another material";
    return s.str();
  }
  for (const auto& r : materials) {
    auto say = [&](int n, const char* what) {
      s << "material " << r.material << ": " << n << " " << what;
      return s.str();
    };
    if (r.degenerate_triangles) return say(r.degenerate_triangles, "degenerate or non-finite triangles");
    if (r.boundary_edges) return say(r.boundary_edges, "boundary edges (mesh not closed)");
    if (r.nonmanifold_edges) return say(r.nonmanifold_edges, "non-manifold edges");
    if (r.misoriented_edges) return say(r.misoriented_edges, "inconsistently oriented edges");
    if (r.nonmanifold_vertices) return say(r.nonmanifold_vertices, "non-manifold vertices");
    if (!(r.volume > 0.0)) {
      s << "material " << r.material << ": enclosed volume " << r.volume << " is not positive";
      return s.str();
    }
  }
  return {};
}

MeshReport validate(const SurfaceMesh& mesh) {
  MeshReport report;
  for (const Triangle& t : mesh.triangles()) {
    for (int v : t.v) {
      if (mesh.vertex_materials()[v] != t.material) {
        ++report.mixed_triangles;
        break;
      }
    }
  }
  for (MaterialId m : mesh.materials()) report.materials.push_back(check_material(mesh.material_mesh(m)));
  return report;
}

}  // namespace meniscus::tracker

