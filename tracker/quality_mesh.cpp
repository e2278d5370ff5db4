// Shared state and predicates of the §7 edge operations.
#include "tracker/quality_mesh.hpp"

#include <array>
#include <cmath>

namespace meniscus::tracker {

MeshQualityStats& MeshQualityStats::operator+=(const MeshQualityStats& o) {
  splits += o.splits, collapses += o.collapses, flips += o.flips, smoothed += o.smoothed, pinches += o.pinches;
  debris += o.debris, rejected += o.rejected;
  volume_change += o.volume_change;
  return *this;
}

QualityMesh::QualityMesh(const SurfaceMesh& m, const MeshQualityOptions& options)
    : pos(m.positions()),
      vmat(m.vertex_materials()),
      vert_dead(m.vertex_count(), 0),
      conn(m),
      twins(m.positions(), m.vertex_materials()),
      o(options),
      cos_feature(std::cos(options.feature_angle * 3.14159265358979 / 180.0)) {
  tmat.reserve(m.triangle_count());
  for (const Triangle& t : m.triangles()) tmat.push_back(t.material);
}

Vec3 QualityMesh::normal(int t) const {
  const auto& v = conn.triangle(t);
  return (pos[v[1]] - pos[v[0]]).cross(pos[v[2]] - pos[v[0]]);
}

double QualityMesh::volume(int t) const {
  const auto& v = conn.triangle(t);
  return volume_of(pos[v[0]], pos[v[1]], pos[v[2]]);
}

double QualityMesh::total_volume() const {
  double v = 0;
  for (int t = 0; t < conn.triangle_slots(); ++t) {
    if (conn.alive(t)) v += volume(t);
  }
  return v;
}

bool QualityMesh::feature_edge(int a, int b) const {
  const EdgeTriangles e = conn.edge(a, b);
  if (!e.manifold()) return true;
  const Vec3 n1 = normal(e.forward), n2 = normal(e.backward);
  return n1.dot(n2) < cos_feature * n1.norm() * n2.norm();
}

void QualityMesh::give_volume(std::span<const int> verts, double amount) {
  std::vector<int> free;
  for (int v : verts) {
    if (!vert_dead[v] && !twins.locked(v) && !feature_vertex(v)) free.push_back(v);
  }
  for (int v : free) {
    // The volume is linear in one vertex's position, with gradient sum(b x c) / 6 over its
    // triangles (a, b, c), which is the sum of their area normals over 6.
    Vec3 grad = Vec3::Zero();
    for (int t : conn.triangles_at(v)) grad += normal(t) / 6.0;
    if (grad.squaredNorm() == 0) continue;
    const Vec3 move = amount / static_cast<double>(free.size()) / grad.squaredNorm() * grad;
    // A long move means a small gradient: it would shape the surface rather than mend it.
    if (move.norm() > 0.01 * o.h || folds_if_moved(v, move)) continue;
    pos[v] += move;
    if (twins.of(v) >= 0) pos[twins.of(v)] = pos[v];
  }
}

bool QualityMesh::folds_if_moved(int v, const Vec3& d) const {
  for (int t : conn.triangles_at(v)) {
    const auto& w = conn.triangle(t);
    std::array<Vec3, 3> x;
    for (int i = 0; i < 3; ++i) x[i] = pos[w[i]] + (w[i] == v ? d : Vec3::Zero());
    if ((x[1] - x[0]).cross(x[2] - x[0]).dot(normal(t)) <= 0) return true;
  }
  return false;
}

bool QualityMesh::feature_vertex(int v) const {
  for (int w : conn.one_ring(v)) {
    if (feature_edge(v, w)) return true;
  }
  return false;
}

int QualityMesh::add_vertex(const Vec3& p, MaterialId m) {
  pos.push_back(p), vmat.push_back(m), vert_dead.push_back(0);
  twins.add_vertex();
  return conn.add_vertex();
}

int QualityMesh::add_triangle(const std::array<int, 3>& v, MaterialId m) {
  tmat.push_back(m);
  return conn.add_triangle(v);
}

std::vector<std::pair<int, int>> QualityMesh::edges() const {
  std::vector<std::pair<int, int>> e;
  for (int t = 0; t < conn.triangle_slots(); ++t) {
    if (!conn.alive(t)) continue;
    const auto& v = conn.triangle(t);
    for (int i = 0; i < 3; ++i) {
      if (v[i] < v[(i + 1) % 3]) e.emplace_back(v[i], v[(i + 1) % 3]);
    }
  }
  return e;
}

void QualityMesh::checkpoint() const {
  if (o.after_operation) o.after_operation(result());
}

SurfaceMesh QualityMesh::result() const {
  SurfaceMesh out;
  std::vector<int> remap(pos.size(), -1);
  for (int v = 0; v < static_cast<int>(pos.size()); ++v) {
    if (!vert_dead[v] && !conn.triangles_at(v).empty()) remap[v] = out.add_vertex(pos[v], vmat[v]);
  }
  for (int t = 0; t < conn.triangle_slots(); ++t) {
    const auto& v = conn.triangle(t);
    if (conn.alive(t)) out.add_triangle(remap[v[0]], remap[v[1]], remap[v[2]], tmat[t]);
  }
  return out;
}

}  // namespace meniscus::tracker
