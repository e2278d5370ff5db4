// Body meshes (icosphere, box, layer, mesh file) and exact carving of nested bodies.
#include "pipeline/initial_surfaces.hpp"

#include <functional>

#include "pipeline/body_shapes.hpp"
#include "pipeline/input_error.hpp"
#include "pipeline/mesh_body.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/rls_contour.hpp"
#include "tracker/winding_number.hpp"

namespace meniscus::pipeline {
namespace {

using tracker::SurfaceMesh;

struct Body {
  const BodyDesc* desc;
  const MaterialDesc* material;
  SurfaceMesh mesh;                       // outward surface, labelled with the material id
  std::function<bool(const Vec3&)> inside;
  Aabb bounds;
  std::vector<int> shells;  // bodies carved out of this one
  bool alive = true;
};

enum class Relation { disjoint, inside, contains, partial };

// Where body n stands relative to body e, from each one's vertices tested against the other's
// shape. Exact for convex shapes; for meshes from files it is as good as their sampling.
Relation relate(const Body& n, const Body& e) {
  if (!n.bounds.overlaps(e.bounds)) return Relation::disjoint;
  size_t n_in = 0, e_in = 0;
  for (const Vec3& p : n.mesh.positions()) n_in += e.inside(p);
  for (const Vec3& p : e.mesh.positions()) e_in += n.inside(p);
  const size_t nn = n.mesh.positions().size(), ne = e.mesh.positions().size();
  if (n_in == nn && e_in == 0) return Relation::inside;
  if (e_in == ne && n_in == 0) return Relation::contains;
  if (n_in == 0 && e_in == 0) return Relation::disjoint;
  return Relation::partial;
}

// The silhouette of two spheres joined by a neck (a double bulb's cavity grown by `grow`, or a
// dumbbell), from the bottom pole up in `steps` rows, as (radius, height above the centre).
std::vector<std::array<double, 2>> bulb_silhouette(const BodyDesc& d, double grow, int steps) {
  const double y0 = d.center.y() - 0.5 * d.height - d.radius - grow, y1 = d.center.y() + 0.5 * d.height + d.radius + grow;
  std::vector<std::array<double, 2>> side;
  for (int s = 0; s <= steps; ++s) {
    const double y = y0 + (y1 - y0) * s / steps;
    side.push_back({s == 0 || s == steps ? 0.0 : std::max(0.0, double_bulb_radius(d, y, grow)), y - d.center.y()});
  }
  return side;
}

constexpr double kPi = 3.14159265358979;

// The vertices of a body's face at the perturbation's height move up by its wave; two touching
// bodies with the same wave keep coincident faces.
void perturb_face(tracker::SurfaceMesh& mesh, const BodyDesc& d, const Aabb& dom) {
  if (d.perturb_amplitude == 0) return;
  const double tol = 1e-9 * dom.size().maxCoeff();
  for (Vec3& x : mesh.mutable_positions()) {
    if (std::abs(x.y() - d.perturb_height) > tol) continue;
    x.y() += perturb_wave(d, dom, x);
  }
}

// A box, or a layer across the domain up to its height, with its top optionally waved.
void box_body(Body& b, const BodyDesc& d, const Aabb& dom, double edge) {
  const Vec3 lo = d.shape == BodyShape::box ? d.min : dom.min;
  const Vec3 hi = d.shape == BodyShape::box ? d.max : Vec3(dom.max.x(), d.height, dom.max.z());
  b.mesh = tracker::make_box(lo, hi, edge, b.material->id);
  perturb_face(b.mesh, d, dom);
  b.inside = [lo, hi](const Vec3& p) { return (p.array() > lo.array()).all() && (p.array() < hi.array()).all(); };
}

// Bodies of revolution: cylinder, glass, double bulb and dumbbell, as lathed profiles.
void lathe_body(Body& b, const BodyDesc& d, const Aabb& dom, double edge) {
  const auto segments_for = [edge](double r) {
    return std::clamp(static_cast<int>(std::ceil(2 * kPi * r / edge)), 12, 1024);
  };
  const auto steps_for = [edge, &d](double reach) {
    return std::max(16, static_cast<int>(std::ceil((d.height + 2 * reach) / (0.5 * edge))));
  };
  const MaterialId id = b.material->id;
  const double r = d.radius, h = d.height, w = d.wall, bt = d.base;
  switch (d.shape) {
    case BodyShape::cylinder: {
      // A waved cap needs rings inside it to carry the wave (a plain cap is one fan).
      const int rings = d.perturb_amplitude != 0 ? std::max(1, static_cast<int>(std::ceil(r / edge))) : 1;
      std::vector<std::array<double, 2>> profile;
      for (int i = 0; i <= rings; ++i) profile.push_back({r * i / rings, 0});
      for (int i = rings; i >= 0; --i) profile.push_back({r * i / rings, h});
      b.mesh = tracker::make_lathe(d.center, profile, segments_for(r), id);
      perturb_face(b.mesh, d, dom);
      b.inside = [sdf = body_sdf(d, dom)](const Vec3& p) { return sdf(p) < 0; };
      break;
    }
    case BodyShape::hemisphere: {
      // The flat face in rings (a fan would be slivers), then the dome up to the pole.
      const int rings = std::max(1, static_cast<int>(std::ceil(r / edge)));
      const int arcs = std::max(4, static_cast<int>(std::ceil(0.5 * kPi * r / edge)));
      std::vector<std::array<double, 2>> profile;
      for (int i = 0; i <= rings; ++i) profile.push_back({r * i / rings, 0});
      for (int i = 1; i <= arcs; ++i) {
        const double a = 0.5 * kPi * i / arcs;
        profile.push_back({i == arcs ? 0.0 : r * std::cos(a), r * std::sin(a)});
      }
      b.mesh = tracker::make_lathe(d.center, profile, segments_for(r), id);
      b.inside = [sdf = body_sdf(d, dom)](const Vec3& p) { return sdf(p) < 0; };
      break;
    }
    case BodyShape::glass:
      b.mesh = tracker::make_lathe(d.center, {{0, 0}, {r, 0}, {r, h}, {r - w, h}, {r - w, bt}, {0, bt}},
                                   segments_for(r), id);
      b.inside = [](const Vec3&) { return false; };  // a glass is a solid: it never carves
      break;
    case BodyShape::double_bulb: {
      // Outer silhouette up from the bottom pole, inner silhouette back down: the lathe makes
      // the shell's two closed surfaces (its segments along the axis make none).
      const int steps = steps_for(r + w);
      std::vector<std::array<double, 2>> profile = bulb_silhouette(d, w, steps);
      const std::vector<std::array<double, 2>> inner = bulb_silhouette(d, 0.0, steps);
      profile.insert(profile.end(), inner.rbegin(), inner.rend());
      b.mesh = tracker::make_lathe(d.center, profile, segments_for(r + w), id);
      b.inside = [](const Vec3&) { return false; };  // a container: it never carves
      break;
    }
    default:  // dumbbell
      b.mesh = tracker::make_lathe(d.center, bulb_silhouette(d, 0.0, steps_for(r)), segments_for(r), id);
      b.inside = [sdf = body_sdf(d, dom)](const Vec3& p) { return sdf(p) < 0; };
      break;
  }
}

// The explicit body of a scene entry: its outward mesh and inside test (nullopt after an error).
std::optional<Body> make_body(const BodyDesc& d, const MaterialDesc& mat, const Aabb& dom, double edge,
                              Diagnostics& diag) {
  Body b{&d, &mat, {}, {}, {}, {}, true};
  switch (d.shape) {
    case BodyShape::slotted_sphere: {
      // No direct construction: contour the shape at the body's edge length.
      const auto sdf = body_sdf(d, dom);
      tracker::RegionalLevelSet shape(dom, edge);
      shape.initialize({{shape.add_region(mat.id), sdf}});
      b.mesh.append(tracker::contour_regions(shape).at(0).mesh);
      b.inside = [sdf](const Vec3& p) { return sdf(p) < 0; };
      break;
    }
    case BodyShape::sphere: {
      b.mesh = tracker::make_icosphere(d.center, d.radius, edge, mat.id);
      const Vec3 c = d.center;
      const double r2 = d.radius * d.radius;
      b.inside = [c, r2](const Vec3& p) { return (p - c).squaredNorm() < r2; };
      break;
    }
    case BodyShape::box:
    case BodyShape::layer:
      box_body(b, d, dom, edge);
      break;
    case BodyShape::cylinder:
    case BodyShape::hemisphere:
    case BodyShape::glass:
    case BodyShape::double_bulb:
    case BodyShape::dumbbell:
      lathe_body(b, d, dom, edge);
      break;
    case BodyShape::mesh: {
      auto mesh = load_body_mesh(d, mat, dom, diag);
      if (!mesh) return std::nullopt;
      b.mesh = std::move(*mesh);
      const tracker::MaterialMesh mm = b.mesh.material_mesh(mat.id);
      b.inside = [mm](const Vec3& p) { return tracker::winding_number(mm.positions, mm.triangles, p) > 0.5; };
      break;
    }
  }
  b.bounds = b.mesh.bounds();
  return b;
}

// Later bodies carve earlier ones; solids stand apart as static containers. A body inside one
// of another material becomes its shell; inside one of its own material, it goes.
void carve_nested(std::vector<Body>& bodies, std::vector<std::string>& warnings) {
  for (size_t i = 0; i < bodies.size(); ++i) {
    Body& n = bodies[i];
    if (n.material->kind == MaterialKind::solid) continue;
    int owner = -1;
    for (size_t j = 0; j < i; ++j) {
      Body& e = bodies[j];
      if (!e.alive || e.material->kind == MaterialKind::solid) continue;
      const Relation rel = relate(n, e);
      if (rel == Relation::contains) {
        e.alive = false;
      } else if (rel == Relation::inside) {
        owner = static_cast<int>(j);
      } else if (rel == Relation::partial) {
        owner = -2 - static_cast<int>(j);
      }
    }
    if (owner >= 0) {
      Body& e = bodies[owner];
      if (e.material == n.material) {
        n.alive = false;  // already that material there
      } else {
        e.shells.push_back(static_cast<int>(i));
      }
    } else if (owner <= -2) {
      warnings.push_back(n.desc->pointer + " overlaps " + bodies[-2 - owner].desc->pointer +
                         " partly; the overlap is kept as it is until the topology pass resolves it");
    }
  }
}

// S from the bodies left after carving: each liquid's mesh with its shells turned inward;
// solids apart.
void assemble(const std::vector<Body>& bodies, InitialSurfaces& out) {
  for (const Body& b : bodies) {
    if (!b.alive) continue;
    if (b.material->kind == MaterialKind::solid) {
      out.solids.push_back({b.desc->material, b.mesh.material_mesh(b.material->id), b.desc->shape});
      continue;
    }
    if (b.material->kind != MaterialKind::liquid) continue;  // air is the background medium
    out.liquids.append(b.mesh);
    for (int s : b.shells) {
      if (bodies[s].alive) out.liquids.append(bodies[s].mesh, true, b.material->id);
    }
  }
}

}  // namespace

InitialSurfaces build_initial_surfaces(const SceneDesc& scene) {
  Diagnostics diag(scene.source.empty() ? scene.name : scene.source.string());
  InitialSurfaces out;
  std::vector<Body> bodies;
  std::vector<std::pair<MaterialId, std::function<double(const Vec3&)>>> rls_bodies;
  std::vector<std::pair<MaterialId, tracker::MaterialMesh>> rls_meshes;
  const Aabb& dom = scene.domain;
  for (const BodyDesc& d : scene.bodies) {
    const MaterialDesc& mat = scene.materials.at(d.material);
    const bool all_rls = scene.tracker.representation == Representation::rls && mat.kind != MaterialKind::solid;
    const bool rls = d.representation == Representation::rls || all_rls;
    if (d.start > 0) {
      if (auto b = make_body(d, mat, dom, d.edge_length > 0 ? d.edge_length : scene.h(), diag)) {
        out.later.push_back({d.start_frame(scene.time.fps), std::move(b->mesh), rls});
      }
      continue;
    }
    if (rls) {
      if (d.shape != BodyShape::mesh) {
        rls_bodies.emplace_back(mat.id, region_sdf(d, dom));
      } else if (auto mesh = load_body_mesh(d, mat, dom, diag)) {
        rls_meshes.emplace_back(mat.id, mesh->material_mesh(mat.id));
      }
      continue;
    }
    if (auto b = make_body(d, mat, dom, d.edge_length > 0 ? d.edge_length : scene.h(), diag)) {
      bodies.push_back(std::move(*b));
    }
  }
  diag.throw_if_any();
  carve_nested(bodies, out.warnings);
  if (!rls_bodies.empty() || !rls_meshes.empty()) {
    out.rls.emplace(dom, scene.h(), scene.tracker.rls_band);
    std::vector<tracker::ImplicitRegion> shapes;
    std::vector<tracker::MeshRegion> meshes;
    for (const auto& [material, sdf] : rls_bodies) shapes.push_back({out.rls->add_region(material), sdf});
    for (auto& [material, mesh] : rls_meshes) meshes.push_back({out.rls->add_region(material), std::move(mesh)});
    out.rls->initialize(shapes, meshes);
  }
  assemble(bodies, out);
  return out;
}

}  // namespace meniscus::pipeline
