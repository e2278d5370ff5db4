// Regions back to mesh (§7): condition 1 by contour area, condition 2 by wrapping material.
#include "tracker/rls_to_mesh.hpp"

#include <map>

#include "tracker/region_coupling.hpp"
#include "tracker/rls_contour.hpp"
#include "tracker/triangle_grid.hpp"

namespace meniscus::tracker {

MaterialId wrapping_material(const MaterialMesh& contour, double h,
                             const std::function<MaterialId(const Vec3&)>& ether_material, bool liquid_only) {
  std::map<MaterialId, double> area;
  const auto& p = contour.positions;
  for (const auto& t : contour.triangles) {
    const Vec3 n = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    const double a = 0.5 * n.norm();
    if (a == 0) continue;
    // Half a cell out of the centroid: past the contour, inside whatever the region touches.
    const Vec3 out = (p[t[0]] + p[t[1]] + p[t[2]]) / 3.0 + 0.5 * h * n / (2 * a);
    area[ether_material(out)] += a;
  }
  MaterialId best = kAir;
  double most = -1;
  for (const auto& [m, a] : area) {
    if (liquid_only && (m < kFirstLiquid || m == contour.material)) continue;
    if (a > most) best = m, most = a;
  }
  return best;
}

std::vector<int> regions_to_mesh(RegionalLevelSet& rls, std::span<const RegionMesh> contours,
                                 const std::map<int, MaterialMesh>& surfaces, SurfaceMesh& mesh,
                                 double h, const InterconversionOptions& options,
                                 const std::function<MaterialId(const Vec3&)>& ether_material) {
  std::vector<int> converted;
  if (!options.enabled || rls.region_count() <= 1) return converted;
  const std::vector<std::array<int, 3>> corners = triangle_corners(mesh);
  const double near = options.near * h;
  const TriangleGrid bins(mesh.positions(), corners, std::max(2 * h, near));
  auto close_to_s = [&](const MaterialMesh& m) {
    if (near <= 0 || corners.empty()) return false;
    for (const Vec3& x : m.positions) {
      if (bins.distance(x, near) < near) return true;
    }
    return false;
  };
  for (const RegionMesh& r : contours) {
    if (r.mesh.triangles.empty() || rls.region(r.code).wrapping >= kFirstLiquid) continue;  // a film keeps it
    const double area = surface_area(r.mesh.positions, r.mesh.triangles);
    const MaterialId wrap = wrapping_material(r.mesh, h, ether_material);
    const bool large = area > options.max_area * h * h;
    const bool unwrapped = options.wrapped_by_gas_to_mesh && wrap < kFirstLiquid;
    const bool attached = rls.region(r.code).attached;
    if (!large && !unwrapped && (attached || !close_to_s(r.mesh))) continue;
    // Without the S+ of this frame's pass its cavity in S is older than its contour: it waits.
    if (attached && !surfaces.count(r.code)) continue;
    // An attached region thinner than the mesh level holds (a lens spread on a surface) stays:
    // type-1 remeshing on the 2h cells would erase it, where type-2 keeps it at h.
    if (attached && feature_size(r.mesh, h) < options.min_feature * h) continue;
    converted.push_back(r.code);
    if (attached) {  // S holds its cavity; its S+ is the twin of that cavity
      if (r.mesh.material >= kFirstLiquid) mesh.append(surfaces.at(r.code));
      continue;
    }
    // The region's own liquid as a closed mesh (none for air), and its cavity in the liquid
    // that wraps it (none for a gas or solid), coincident with it.
    if (r.mesh.material >= kFirstLiquid) mesh.append(r.mesh);
    if (wrap >= kFirstLiquid && wrap != r.mesh.material) {
      MaterialMesh cavity = r.mesh;
      cavity.material = wrap;
      for (auto& t : cavity.triangles) std::swap(t[1], t[2]);
      mesh.append(cavity);
    }
  }
  if (!converted.empty()) remove_regions(rls, converted);
  return converted;
}

}  // namespace meniscus::tracker
