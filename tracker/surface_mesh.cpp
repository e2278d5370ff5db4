// The multi-material surface mesh S (paper §3.1, §6.1) and its per-material views.
#include "tracker/surface_mesh.hpp"

#include <algorithm>

#include "base/check.hpp"

namespace meniscus::tracker {

int SurfaceMesh::add_vertex(const Vec3& p, MaterialId m) {
  positions_.push_back(p);
  vertex_materials_.push_back(m);
  return vertex_count() - 1;
}

int SurfaceMesh::add_triangle(int a, int b, int c, MaterialId m) {
  for (int v : {a, b, c}) {
    MENISCUS_CHECK(v >= 0 && v < vertex_count(), "triangle vertex index out of range");
    MENISCUS_CHECK(vertex_materials_[v] == m, "triangle and vertex materials differ");
  }
  MENISCUS_CHECK(a != b && b != c && a != c, "degenerate triangle index triple");
  triangles_.push_back({{a, b, c}, m});
  return triangle_count() - 1;
}

void SurfaceMesh::append(const SurfaceMesh& other, bool reversed, MaterialId as_material) {
  const int base = vertex_count();
  for (int i = 0; i < other.vertex_count(); ++i) {
    add_vertex(other.positions_[i], as_material >= 0 ? as_material : other.vertex_materials_[i]);
  }
  for (const Triangle& t : other.triangles_) {
    std::array<int, 3> v = {t.v[0] + base, t.v[1] + base, t.v[2] + base};
    if (reversed) std::swap(v[1], v[2]);
    triangles_.push_back({v, as_material >= 0 ? as_material : t.material});
  }
}

void SurfaceMesh::swap_positions(std::vector<Vec3>& p) {
  MENISCUS_CHECK(p.size() == positions_.size(), "swap_positions needs one position per vertex");
  positions_.swap(p);
}

std::pair<std::vector<Vec3>, std::vector<Triangle>> SurfaceMesh::release() && {
  vertex_materials_.clear();
  return {std::move(positions_), std::move(triangles_)};
}

void SurfaceMesh::append(const MaterialMesh& m) {
  const int base = vertex_count();
  for (const Vec3& p : m.positions) add_vertex(p, m.material);
  for (const auto& t : m.triangles) add_triangle(base + t[0], base + t[1], base + t[2], m.material);
}

void SurfaceMesh::remove_material(MaterialId m) {
  remove_triangles([m](const Triangle& t) { return t.material == m; });  // m's vertices go with them
}

void SurfaceMesh::remove_triangles(const std::function<bool(const Triangle&)>& drop) {
  std::erase_if(triangles_, drop);
  remove_unused_vertices();
}

std::vector<std::pair<int, int>> SurfaceMesh::replace_triangles(std::span<const int> removed,
                                                                 std::span<const Triangle> added) {
  for (const Triangle& t : added) {
    for (int v : t.v) MENISCUS_DCHECK(v >= 0 && v < vertex_count() && vertex_materials_[v] == t.material, "bad splice");
  }
  size_t k = 0;
  for (; k < removed.size() && k < added.size(); ++k) triangles_[removed[k]] = added[k];
  for (size_t a = k; a < added.size(); ++a) triangles_.push_back(added[a]);
  // Slots left over, from the highest: each slot above the current one is kept by now, so the
  // last triangle is either this slot itself or one to keep.
  std::vector<std::pair<int, int>> moves;
  for (size_t i = removed.size(); i-- > k;) {
    const int last = triangle_count() - 1;
    if (last != removed[i]) {
      triangles_[removed[i]] = triangles_[last];
      moves.emplace_back(last, removed[i]);
    }
    triangles_.pop_back();
  }
  return moves;
}

void SurfaceMesh::reserve(int vertices, int triangles) {
  positions_.reserve(vertices);
  vertex_materials_.reserve(vertices);
  triangles_.reserve(triangles);
}

void SurfaceMesh::remove_unused_vertices() {
  std::vector<int> remap(positions_.size(), -1);
  for (const Triangle& t : triangles_) {
    for (int v : t.v) remap[v] = 0;
  }
  int kept = 0;
  for (int i = 0; i < vertex_count(); ++i) {
    if (remap[i] < 0) continue;
    remap[i] = kept;
    positions_[kept] = positions_[i];
    vertex_materials_[kept] = vertex_materials_[i];
    ++kept;
  }
  positions_.resize(kept);
  vertex_materials_.resize(kept);
  for (Triangle& t : triangles_) {
    for (int& v : t.v) v = remap[v];
  }
}

std::vector<MaterialId> SurfaceMesh::materials() const {
  std::vector<MaterialId> out;
  for (const Triangle& t : triangles_) out.push_back(t.material);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

MaterialMesh SurfaceMesh::material_mesh(MaterialId m) const {
  MaterialMesh out;
  out.material = m;
  std::vector<int> remap(positions_.size(), -1);
  for (const Triangle& t : triangles_) {
    if (t.material != m) continue;
    std::array<int, 3> tri;
    for (int k = 0; k < 3; ++k) {
      int& r = remap[t.v[k]];
      if (r < 0) {
        r = static_cast<int>(out.positions.size());
        out.positions.push_back(positions_[t.v[k]]);
      }
      tri[k] = r;
    }
    out.triangles.push_back(tri);
  }
  return out;
}

Aabb SurfaceMesh::bounds() const {
  Aabb b;
  for (const Vec3& p : positions_) b.extend(p);
  return b;
}

double enclosed_volume(std::span<const Vec3> positions, std::span<const std::array<int, 3>> tris) {
  // Terms summed in triangle order, so the value does not depend on thread count. Positions
  // are taken relative to one vertex: the volume of a closed mesh does not change, and the
  // products stay small for bodies far from the origin.
  if (tris.empty()) return 0.0;
  const Vec3 o = positions[tris[0][0]];
  double v = 0.0;
  for (const auto& t : tris) {
    v += (positions[t[0]] - o).cross(positions[t[1]] - o).dot(positions[t[2]] - o);
  }
  return v / 6.0;
}

double surface_area(std::span<const Vec3> positions, std::span<const std::array<int, 3>> tris) {
  double a = 0.0;
  for (const auto& t : tris) a += (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]).norm();
  return 0.5 * a;
}

std::vector<std::array<int, 3>> triangle_corners(const SurfaceMesh& mesh) {
  std::vector<std::array<int, 3>> corners;
  corners.reserve(mesh.triangle_count());
  for (const Triangle& t : mesh.triangles()) corners.push_back(t.v);
  return corners;
}

}  // namespace meniscus::tracker
