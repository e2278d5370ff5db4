// Finding the blocks and pockets of S that §3.2 models with RLS, and their feature size (Eq. 2).
#include "tracker/mesh_to_rls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "tracker/contact_twins.hpp"
#include "tracker/mesh_connectivity.hpp"
#include "tracker/point_triangle.hpp"
#include "tracker/triangle_grid.hpp"
#include "tracker/rls_contour.hpp"

namespace meniscus::tracker {

namespace {

// D(X_i), the distance from vertex i to the medial axis, as the radius of the largest ball
// tangent to the surface at X_i (centre along the inward normal) with no vertex inside: the
// shrinking-ball estimate. From r (half the inward chord), the ball shrinks to pass through the
// vertex nearest its centre until no vertex is inside.
double medial_radius(const std::vector<Vec3>& p, int i, const Vec3& inward, double r) {
  for (int round = 0; round < 32; ++round) {
    const Vec3 c = p[i] + r * inward;
    int nearest = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int v = 0; v < static_cast<int>(p.size()); ++v) {
      const double d = (p[v] - c).squaredNorm();
      if (v != i && d < best && (p[v] - p[i]).squaredNorm() > 1e-18) best = d, nearest = v;
    }
    if (nearest < 0 || std::sqrt(best) >= r * (1 - 1e-9)) break;
    const Vec3 q = p[nearest] - p[i];
    const double towards = 2 * inward.dot(q);
    if (towards <= 0) break;
    const double shrunk = q.squaredNorm() / towards;  // the ball through X_i and q, tangent at X_i
    if (!(shrunk < r)) break;
    r = shrunk;
  }
  return r;
}

// The quartic spline kernel: 1 at 0, 0 from 1 on, flat at both ends.
double quartic(double q) { return q >= 1 ? 0.0 : 1 - q * q * (6 - q * (8 - 3 * q)); }

// Per component label of S: its triangles' volume (Eq. 1), material and triangles.
struct Component {
  double volume = 0.0;
  MaterialId material = kAir;
  std::vector<int> triangles;
};

std::map<int, Component> components_of(const SurfaceMesh& mesh, const std::vector<int>& label) {
  std::map<int, Component> out;
  const auto& p = mesh.positions();
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    const Triangle& tri = mesh.triangles()[t];
    Component& c = out[label[tri.v[0]]];
    const Vec3& o = p[label[tri.v[0]]];
    c.volume += (p[tri.v[0]] - o).cross(p[tri.v[1]] - o).dot(p[tri.v[2]] - o) / 6.0;
    c.material = tri.material;
    c.triangles.push_back(t);
  }
  return out;
}

// The component's triangles as a compact mesh labelled `as`, flipped when `reversed`.
MaterialMesh compact(const SurfaceMesh& mesh, const std::vector<int>& tris, MaterialId as, bool reversed) {
  MaterialMesh out;
  out.material = as;
  std::map<int, int> index;
  for (int t : tris) {
    std::array<int, 3> v = mesh.triangles()[t].v;
    if (reversed) std::swap(v[1], v[2]);
    for (int& i : v) {
      const auto [it, fresh] = index.emplace(i, static_cast<int>(out.positions.size()));
      if (fresh) out.positions.push_back(mesh.positions()[i]);
      i = it->second;
    }
    out.triangles.push_back(v);
  }
  return out;
}

// The one component that holds the twins of every vertex of `tris`, or -1 (a vertex without a
// twin, on a triple line, or twins in two components).
int twin_component(const SurfaceMesh& mesh, const std::vector<int>& tris, const ContactTwins& twins,
                   const std::vector<int>& label) {
  int found = -1;
  for (int t : tris) {
    for (int v : mesh.triangles()[t].v) {
      if (!twins.paired(v)) return -1;
      const int c = label[twins.of(v)];
      if (found >= 0 && c != found) return -1;
      found = c;
    }
  }
  return found;
}

// Whether a triangle of S outside the candidate blocks (`candidate` labels) lies within
// `radius` of the block's mesh.
bool near_rest_of_s(const SurfaceMesh& mesh, const TriangleGrid& bins, const std::vector<int>& label,
                    const std::set<int>& candidate, const LiquidBlock& b, double radius) {
  for (const Vec3& x : b.mesh.positions) {
    for (int t : bins.near(x, radius)) {
      const auto& v = mesh.triangles()[t].v;
      if (candidate.count(label[v[0]])) continue;
      if (point_triangle_distance(x, mesh.positions()[v[0]], mesh.positions()[v[1]], mesh.positions()[v[2]]) < radius) {
        return true;
      }
    }
  }
  return false;
}

bool has_twin(const SurfaceMesh& mesh, const std::vector<int>& tris, const ContactTwins& twins) {
  for (int t : tris) {
    for (int v : mesh.triangles()[t].v) {
      if (twins.of(v) != ContactTwins::kNone) return true;
    }
  }
  return false;
}

}  // namespace

double feature_size(const MaterialMesh& block, double h) {
  const auto& p = block.positions;
  std::vector<Vec3> normal(p.size(), Vec3::Zero());
  for (const auto& t : block.triangles) {
    const Vec3 n = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);  // area-weighted
    for (int v : t) normal[v] += n;
  }
  double weighted = 0.0, weights = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (normal[i].squaredNorm() == 0) continue;
    const Vec3 inward = -normal[i].normalized();
    double across = std::numeric_limits<double>::infinity();
    for (const auto& t : block.triangles) {
      if (t[0] == static_cast<int>(i) || t[1] == static_cast<int>(i) || t[2] == static_cast<int>(i)) continue;
      if (const auto s = ray_triangle(p[i], inward, p[t[0]], p[t[1]], p[t[2]])) across = std::min(across, *s);
    }
    if (!std::isfinite(across)) continue;  // a ray through a gap of the mesh: no estimate here
    const double d = medial_radius(p, static_cast<int>(i), inward, 0.5 * across);
    const double weight = 1 - quartic(d / (3 * h));
    weighted += weight * d;
    weights += weight;
  }
  return weights > 1e-12 ? 2 * weighted / weights : 0.0;
}

std::vector<LiquidBlock> find_rls_blocks(const SurfaceMesh& mesh, double h, const InterconversionOptions& options) {
  std::vector<LiquidBlock> blocks;
  if (!options.enabled || mesh.triangle_count() == 0) return blocks;
  const std::vector<int> label = vertex_components(mesh);
  const std::map<int, Component> comps = components_of(mesh, label);
  const double max_volume = options.max_volume * h * h * h;
  const ContactTwins twins(mesh.positions(), mesh.vertex_materials());
  const std::vector<std::array<int, 3>> corners = triangle_corners(mesh);
  const double clearance = 1.5 * options.near * h;
  const TriangleGrid bins(mesh.positions(), corners, std::max(2 * h, clearance));
  std::set<int> taken;
  for (const auto& [key, c] : comps) {
    if (!(std::abs(c.volume) < max_volume) || c.volume == 0 || taken.count(key)) continue;
    LiquidBlock b;
    b.volume = std::abs(c.volume);
    if (c.volume > 0) {  // a liquid block: its twins are one cavity of one other liquid
      const int cavity = twin_component(mesh, c.triangles, twins, label);
      if (cavity < 0 || taken.count(cavity)) continue;
      const Component& around = comps.at(cavity);
      if (around.volume >= 0 || around.material == c.material ||
          twin_component(mesh, around.triangles, twins, label) != key) {
        continue;
      }
      b.around = around.material;
      b.components = {key, cavity};
      b.mesh = compact(mesh, c.triangles, c.material, false);
    } else {  // a pocket: a cavity with nothing meshed inside it is air (debris removal has
              // already taken the inside-out components that are no cavity)
      if (has_twin(mesh, c.triangles, twins)) continue;
      b.around = c.material;
      b.components = {key};
      b.mesh = compact(mesh, c.triangles, kAir, true);
    }
    b.feature = feature_size(b.mesh, h);
    if (!(b.feature > options.min_feature * h)) continue;
    taken.insert(b.components.begin(), b.components.end());
    blocks.push_back(std::move(b));
  }
  // Only blocks clear of what stays in S: one that a surface or a mesh body is about to meet
  // would turn straight back (regions_to_mesh converts regions near S).
  if (clearance > 0) {
    std::erase_if(blocks, [&](const LiquidBlock& b) { return near_rest_of_s(mesh, bins, label, taken, b, clearance); });
  }
  return blocks;
}

double volume_matching_offset(const RegionalLevelSet& like, const MaterialMesh& block) {
  const double target = enclosed_volume(block.positions, block.triangles);
  const Srg& g = like.grid();
  const double cell = g.spacing(0), margin = (like.options().band + 2) * g.h() + cell;
  Aabb box;
  for (const Vec3& x : block.positions) box.extend(x);
  Aabb local;  // whole background cells of `like`, so that both lattices have the same nodes
  local.extend(g.origin() + cell * ((box.min - Vec3::Constant(margin) - g.origin()) / cell).array().floor().matrix());
  local.extend(box.max + Vec3::Constant(margin));
  double offset = 0.0;
  for (int step = 0; step < 4; ++step) {
    RegionalLevelSet trial(local, g.h(), like.options());
    trial.add_mesh_region(block.material, block, offset);
    const std::vector<RegionMesh> contour = contour_regions(trial);
    if (contour.empty() || contour[0].mesh.triangles.empty()) return 0.0;
    const MaterialMesh& c = contour[0].mesh;
    const double area = surface_area(c.positions, c.triangles);
    const double error = target - enclosed_volume(c.positions, c.triangles);
    if (std::abs(error) < 1e-4 * target || area <= 0) break;
    offset += error / area;
  }
  return std::clamp(offset, -0.5 * g.h(), 0.5 * g.h());
}

void remove_blocks(SurfaceMesh& mesh, const std::vector<LiquidBlock>& blocks) {
  if (blocks.empty()) return;
  std::set<int> gone;
  for (const auto& b : blocks) gone.insert(b.components.begin(), b.components.end());
  const std::vector<int> label = vertex_components(mesh);
  mesh.remove_triangles([&](const Triangle& t) { return gone.count(label[t.v[0]]) > 0; });
}

}  // namespace meniscus::tracker
