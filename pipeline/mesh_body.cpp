// Mesh-file bodies: load, place, orient outward, check closed and inside the domain.
#include "pipeline/json_reader.hpp"
#include "pipeline/mesh_body.hpp"

#include <cmath>

#include "pipeline/mesh_io.hpp"
#include "tracker/mesh_validate.hpp"

namespace meniscus::pipeline {

std::optional<tracker::SurfaceMesh> load_body_mesh(const BodyDesc& d, const MaterialDesc& mat, const Aabb& domain,
                                                   Diagnostics& diag) {
  tracker::SurfaceMesh mesh;
  try {
    mesh = load_mesh_file(d.file, mat.id);
  } catch (const InputError& e) {
    diag.error(d.pointer + "/file", e.messages().front());
    return std::nullopt;
  }
  for (Vec3& p : mesh.mutable_positions()) p = d.scale * p + d.translate;
  const Aabb bounds = mesh.bounds();
  const double tol = 1e-9 * d.scale;
  if ((bounds.min.array() < domain.min.array() - tol).any() || (bounds.max.array() > domain.max.array() + tol).any()) {
    diag.error(d.pointer, "the transformed mesh extends outside the domain; adjust scale or translate");
    return std::nullopt;
  }
  const auto report = tracker::validate(mesh);
  const auto* r = report.find(mat.id);
  if (r && r->volume < 0) {  // inward-facing file: turn it outward
    tracker::SurfaceMesh flipped;
    flipped.append(mesh, true);
    mesh = std::move(flipped);
  }
  // Orientation is fixed above, so only the topology decides.
  const std::string defect = report.first_defect();
  if (!defect.empty() && !defect.ends_with("is not positive")) {
    diag.error(d.pointer + "/file", echo_path(d.file.string()) + ": expected a closed manifold mesh, found " + defect);
    return std::nullopt;
  }
  // Closed but flat (a sheet folded onto itself: tests/regressions/ply_flat_mesh): no inside to
  // fill, and no orientation to fix.
  const double extent = bounds.size().maxCoeff();
  if (r && !(std::abs(r->volume) > 1e-9 * extent * extent * extent)) {
    diag.error(d.pointer + "/file", echo_path(d.file.string()) + ": expected a mesh that encloses a volume, found a flat one");
    return std::nullopt;
  }
  return mesh;
}

}  // namespace meniscus::pipeline
