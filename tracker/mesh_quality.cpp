// The §7 quality pass: rounds of split, collapse, flip and smoothing over S (one operation per
// file, on the shared state of tracker/quality_mesh), and debris removal.
#include "tracker/mesh_quality.hpp"

#include <cmath>

#include "tracker/mesh_connectivity.hpp"
#include "tracker/quality_mesh.hpp"
#include "tracker/winding_number.hpp"

namespace meniscus::tracker {

SurfaceMesh improved_mesh_quality(const SurfaceMesh& mesh, const MeshQualityOptions& options, MeshQualityStats& stats) {
  QualityMesh q(mesh, options);
  for (int pass = 0; pass < options.passes; ++pass) {
    split_pass(q);
    collapse_pass(q);
    flip_pass(q);
    const double before = q.total_volume();
    smooth_pass(q);
    q.stats.volume_change += std::abs(q.total_volume() - before);
  }
  stats = q.stats;
  return q.result();
}

MeshQualityStats improve_mesh_quality(SurfaceMesh& mesh, const MeshQualityOptions& options) {
  MeshQualityStats stats;
  mesh = improved_mesh_quality(mesh, options, stats);
  return stats;
}

namespace {

// Whether a component of negative volume lies inside a positive component of its material (a
// cavity: a bubble in water) rather than alone (a body turned inside out, as bodies crushed
// thinner than a cell end). Enclosure needs the enclosing box first; then the winding number of
// one of its vertices against the components whose boxes contain it.
bool is_cavity(const SurfaceMesh& mesh, const std::vector<int>& component, const std::vector<Aabb>& box,
               const std::vector<double>& volume, const std::vector<MaterialId>& material, int c, int vertex) {
  std::vector<char> enclosing(mesh.vertex_count(), 0);
  bool any = false;
  for (int o = 0; o < mesh.vertex_count(); ++o) {
    if (o == c || box[o].empty() || volume[o] <= 0 || material[o] != material[c]) continue;
    if ((box[o].min.array() <= box[c].min.array()).all() && (box[o].max.array() >= box[c].max.array()).all()) {
      enclosing[o] = any = true;
    }
  }
  if (!any) return false;
  std::vector<std::array<int, 3>> tris;
  for (const Triangle& t : mesh.triangles()) {
    if (enclosing[component[t.v[0]]]) tris.push_back(t.v);
  }
  return winding_number(mesh.positions(), tris, mesh.positions()[vertex]) > 0.5;
}

}  // namespace

int remove_debris(SurfaceMesh& mesh, double size, std::vector<RemovedPiece>* pieces, double convert_below) {
  const std::vector<int> component = vertex_components(mesh);
  std::vector<Aabb> box(mesh.vertex_count());
  std::vector<double> volume(mesh.vertex_count(), 0.0);  // Eq. 1 per component, about its root
  std::vector<MaterialId> material(mesh.vertex_count(), kAir);
  const auto& p = mesh.positions();
  for (const Triangle& t : mesh.triangles()) {
    const int c = component[t.v[0]];
    for (int v : t.v) box[c].extend(p[v]);
    const Vec3& o = p[c];
    volume[c] += (p[t.v[0]] - o).cross(p[t.v[1]] - o).dot(p[t.v[2]] - o) / 6.0;
    material[c] = t.material;
  }
  std::vector<char> debris(mesh.vertex_count(), 0);
  int removed = 0;
  for (int c = 0; c < mesh.vertex_count(); ++c) {
    if (box[c].empty()) continue;
    const bool small = (box[c].size().array() < size).all();
    const bool inside_out = volume[c] < 0 && !is_cavity(mesh, component, box, volume, material, c, c);
    const bool tiny = volume[c] > 0 && volume[c] < convert_below;
    if (!small && !(std::abs(volume[c]) < size * size * size) && !inside_out && !tiny) continue;
    debris[c] = 1;
    ++removed;
  }
  if (removed == 0) return 0;
  if (pieces) {
    std::vector<Vec3> sum(mesh.vertex_count(), Vec3::Zero());
    std::vector<int> count(mesh.vertex_count(), 0);
    std::vector<char> seen(mesh.vertex_count(), 0);
    for (const Triangle& t : mesh.triangles()) {
      for (int v : t.v) {
        if (seen[v] || !debris[component[v]]) continue;
        seen[v] = 1;
        sum[component[v]] += p[v];
        ++count[component[v]];
      }
    }
    for (int c = 0; c < mesh.vertex_count(); ++c) {
      if (debris[c]) pieces->push_back({material[c], volume[c], sum[c] / std::max(1, count[c])});
    }
  }
  mesh.remove_triangles([&](const Triangle& t) { return debris[component[t.v[0]]] != 0; });
  return removed;
}

}  // namespace meniscus::tracker

namespace meniscus::tracker {

std::vector<std::pair<std::string, double>> MeshQualityStats::fields() const {
  // volume_change is left out: stats.jsonl has never carried it, and its lines must not change.
  return {{"splits", splits}, {"collapses", collapses}, {"flips", flips}, {"smoothed", smoothed},
          {"pinches", pinches}, {"debris", debris}, {"rejected", rejected}};
}

}  // namespace meniscus::tracker
