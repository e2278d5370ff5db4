// Cutting triangles by lattice planes with shared split vertices, then dropping marked pieces.
#include "tracker/clip_mesh.hpp"

#include <unordered_map>

#include "base/edge_key.hpp"

namespace meniscus::tracker {
namespace {

// The vertex ids and positions under construction, with one split vertex per cut edge: an
// edge is cut by the planes it crosses in the order axis, then plane index ascending, and both
// triangles on it ask in that order, so they get the same vertices.
struct Cutter {
  std::vector<Vec3> pos;
  std::vector<MaterialId> mat;
  std::unordered_map<std::uint64_t, int> split;  // edge -> the vertex it was cut at
  double eps;  // in world units

  int side(int v, int axis, double plane) const {
    const double s = pos[v][axis] - plane;
    return s > eps ? 1 : (s < -eps ? -1 : 0);
  }
  int cut(int a, int b, int axis, double plane) {
    auto [it, inserted] = split.try_emplace(edge_key(a, b), -1);
    if (!inserted) return it->second;
    const double sa = pos[a][axis] - plane, sb = pos[b][axis] - plane;
    Vec3 p = pos[a] + (sa / (sa - sb)) * (pos[b] - pos[a]);
    p[axis] = plane;  // exactly on the plane, as every later test expects
    pos.push_back(p);
    mat.push_back(mat[a]);
    it->second = static_cast<int>(pos.size()) - 1;
    return it->second;
  }
  // Splits one triangle by one plane, appending the pieces (orientation kept).
  void split_triangle(const std::array<int, 3>& t, int axis, double plane, std::vector<std::array<int, 3>>& out) {
    std::array<int, 3> s;
    int pos_n = 0, neg_n = 0;
    for (int k = 0; k < 3; ++k) {
      s[k] = side(t[k], axis, plane);
      pos_n += s[k] > 0;
      neg_n += s[k] < 0;
    }
    if (pos_n == 0 || neg_n == 0) {
      out.push_back(t);
      return;
    }
    // Rotate so that vertex 0 is the odd one: the one on the plane, or alone on its side.
    int r = 0;
    if (pos_n + neg_n == 2) {
      while (s[r] != 0) ++r;
    } else {
      const int lone = pos_n == 1 ? 1 : -1;
      while (s[r] != lone) ++r;
    }
    const int v0 = t[r], v1 = t[(r + 1) % 3], v2 = t[(r + 2) % 3];
    if (pos_n + neg_n == 2) {
      const int w = cut(v1, v2, axis, plane);
      out.push_back({v0, v1, w});
      out.push_back({v0, w, v2});
    } else {
      const int w1 = cut(v0, v1, axis, plane), w2 = cut(v2, v0, axis, plane);
      out.push_back({v0, w1, w2});
      out.push_back({w1, v1, v2});
      out.push_back({w1, v2, w2});
    }
  }
  // The vertices along edge a -> b after all cuts, a and b excluded, in order.
  void chain(int a, int b, std::vector<int>& out) const {
    auto it = split.find(edge_key(a, b));
    if (it == split.end()) return;
    chain(a, it->second, out);
    out.push_back(it->second);
    chain(it->second, b, out);
  }
};

// Triangles whose box (grown by eps) meets a marked cell are cut; the rest are kept whole.
std::vector<char> select_triangles(const std::vector<Vec3>& pos, const std::vector<Triangle>& tris,
                                   const MarkedCells& cells, double eps) {
  std::vector<char> selected(tris.size(), 0);
  for (size_t t = 0; t < tris.size(); ++t) {
    Aabb b;
    for (int v : tris[t].v) b.extend(pos[v]);
    const Ijk lo = cells.cell_of(b.min - Vec3::Constant(eps)), hi = cells.cell_of(b.max + Vec3::Constant(eps));
    for (int z = lo[2]; z <= hi[2] && !selected[t]; ++z) {
      for (int y = lo[1]; y <= hi[1] && !selected[t]; ++y) {
        for (int x = lo[0]; x <= hi[0] && !selected[t]; ++x) selected[t] = cells.contains({x, y, z});
      }
    }
  }
  return selected;
}

// Moves the vertices of cut triangles within eps of a lattice plane onto it.
void snap_to_planes(std::vector<Vec3>& pos, const std::vector<Triangle>& tris, const std::vector<char>& selected,
                    const MarkedCells& cells, double eps) {
  std::vector<char> snapped(pos.size(), 0);
  for (size_t t = 0; t < tris.size(); ++t) {
    if (!selected[t]) continue;
    for (int v : tris[t].v) {
      if (snapped[v]) continue;
      snapped[v] = 1;
      for (int a = 0; a < 3; ++a) {
        const double q = cells.coordinate(a, pos[v][a]);
        const double r = std::round(q);
        if (std::abs(q - r) * cells.spacing() <= eps) pos[v][a] = cells.plane(a, static_cast<int>(r));
      }
    }
  }
}

}  // namespace

ClipResult clip_out_cells(const SurfaceMesh& s, const MarkedCells& cells, double snap) {
  ClipResult out;
  const double eps = snap * cells.spacing();
  Cutter cut{s.positions(), s.vertex_materials(), {}, eps};
  const auto& tris = s.triangles();

  const std::vector<char> selected = select_triangles(cut.pos, tris, cells, eps);
  snap_to_planes(cut.pos, tris, selected, cells, eps);
  // Cut each selected triangle by every plane it crosses; keep the pieces outside marked cells.
  std::vector<std::array<int, 3>> pieces, next;
  std::vector<Triangle> kept;
  std::vector<char> kept_near;  // 0 far, 1 near, 2 made by the cut
  kept.reserve(tris.size());
  std::vector<char> cut_vertex(cut.pos.size(), 0);
  for (size_t t = 0; t < tris.size(); ++t) {
    if (selected[t]) {
      for (int v : tris[t].v) cut_vertex[v] = 1;
    }
  }
  for (size_t t = 0; t < tris.size(); ++t) {
    if (!selected[t]) continue;
    ++out.triangles_cut;
    pieces.assign(1, tris[t].v);
    for (int a = 0; a < 3; ++a) {
      double lo = cut.pos[tris[t].v[0]][a], hi = lo;
      for (int v : tris[t].v) {
        lo = std::min(lo, cut.pos[v][a]);
        hi = std::max(hi, cut.pos[v][a]);
      }
      const int first = static_cast<int>(std::floor(cells.coordinate(a, lo))) + 1;
      const int last = static_cast<int>(std::ceil(cells.coordinate(a, hi))) - 1;
      for (int p = first; p <= last; ++p) {
        next.clear();
        for (const auto& piece : pieces) cut.split_triangle(piece, a, cells.plane(a, p), next);
        pieces.swap(next);
      }
    }
    for (const auto& piece : pieces) {
      const Vec3 c = (cut.pos[piece[0]] + cut.pos[piece[1]] + cut.pos[piece[2]]) / 3.0;
      if (cells.contains(cells.cell_of(c))) {
        ++out.triangles_removed;
      } else {
        kept.push_back({piece, tris[t].material});
        kept_near.push_back(2);
      }
    }
  }
  // Whole triangles beside cut ones may have had an edge cut: fan them from their centroid
  // over the vertices on their edges, so no T-junction is left.
  std::vector<int> ring;
  for (size_t t = 0; t < tris.size(); ++t) {
    if (selected[t]) continue;
    const auto& v = tris[t].v;
    ring.clear();
    for (int k = 0; k < 3; ++k) {
      ring.push_back(v[k]);
      cut.chain(v[k], v[(k + 1) % 3], ring);
    }
    if (ring.size() == 3) {
      kept.push_back(tris[t]);
      kept_near.push_back(cut_vertex[v[0]] || cut_vertex[v[1]] || cut_vertex[v[2]]);
      continue;
    }
    const int c = static_cast<int>(cut.pos.size());
    cut.pos.push_back((cut.pos[v[0]] + cut.pos[v[1]] + cut.pos[v[2]]) / 3.0);
    cut.mat.push_back(tris[t].material);
    for (size_t k = 0; k < ring.size(); ++k) {
      kept.push_back({{ring[k], ring[(k + 1) % ring.size()], c}, tris[t].material});
      kept_near.push_back(2);
    }
  }
  for (size_t i = 0; i < cut.pos.size(); ++i) out.mesh.add_vertex(cut.pos[i], cut.mat[i]);
  for (size_t i = 0; i < kept.size(); ++i) {
    out.mesh.add_triangle(kept[i].v[0], kept[i].v[1], kept[i].v[2], kept[i].material);
    if (kept_near[i]) out.near.push_back(static_cast<int>(i));
    if (kept_near[i] == 2) out.cut.push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace meniscus::tracker
