// The tracker's state as bytes, for checkpoints (issue "Long runs"): S with its materials, the
// RLS (its SRG by cell levels, from which the node order follows, its values and regions), the
// last topology pass's memory (G_old, its field, S as that pass left it), the counters, the
// particles and the volumes restoration aims at.
// Loading checks every size against the grids it belongs to, so a damaged file is an error.
#include <array>
#include <map>
#include <stdexcept>
#include <string>

#include "base/binary_stream.hpp"
#include "tracker/surface_tracker.hpp"

namespace meniscus::tracker {
namespace {

void fail(const std::string& what) { throw std::runtime_error("tracker state: " + what); }

void put_points(BinaryWriter& out, const std::vector<Vec3>& p) {
  std::vector<std::array<double, 3>> a(p.size());
  for (size_t i = 0; i < p.size(); ++i) a[i] = {p[i][0], p[i][1], p[i][2]};
  out.put_vector(a);
}

std::vector<Vec3> get_points(BinaryReader& in) {
  const auto a = in.get_vector<std::array<double, 3>>();
  std::vector<Vec3> p(a.size());
  for (size_t i = 0; i < a.size(); ++i) p[i] = Vec3(a[i][0], a[i][1], a[i][2]);
  return p;
}

void check_triangles(const std::vector<Triangle>& tris, size_t vertices) {
  for (const Triangle& t : tris) {
    for (int v : t.v) {
      if (v < 0 || size_t(v) >= vertices) fail("a triangle names a vertex that does not exist");
    }
  }
}

void put_mesh(BinaryWriter& out, const SurfaceMesh& m) {
  put_points(out, m.positions());
  out.put_vector(m.vertex_materials());
  out.put_vector(m.triangles());
}

SurfaceMesh get_mesh(BinaryReader& in) {
  const std::vector<Vec3> p = get_points(in);
  const auto materials = in.get_vector<MaterialId>();
  const auto tris = in.get_vector<Triangle>();
  if (materials.size() != p.size()) fail("vertex materials do not match the vertices");
  check_triangles(tris, p.size());
  SurfaceMesh m;
  m.reserve(static_cast<int>(p.size()), static_cast<int>(tris.size()));
  for (size_t i = 0; i < p.size(); ++i) m.add_vertex(p[i], materials[i]);
  for (const Triangle& t : tris) {
    for (int v : t.v) {
      if (materials[v] != t.material) fail("a triangle and its vertices name different materials");
    }
    m.add_triangle(t.v[0], t.v[1], t.v[2], t.material);
  }
  return m;
}

void put_grid(BinaryWriter& out, const Srg& g) {
  out.put(g.h());
  out.put(std::array<double, 3>{g.origin()[0], g.origin()[1], g.origin()[2]});
  out.put(g.cells());
  out.put_vector(g.cell_levels());
}

// The lattice rebuilt from its origin, spacing and cell count, refined as it was: the node
// numbering follows from the cell levels alone.
Srg get_grid(BinaryReader& in) {
  const double h = in.get<double>();
  const auto o = in.get<std::array<double, 3>>();
  const Ijk cells = in.get<Ijk>();
  const auto levels = in.get_vector<std::uint8_t>();
  if (!(h > 0) || cells[0] < 1 || cells[1] < 1 || cells[2] < 1 || cells[0] > (1 << 20) || cells[1] > (1 << 20) ||
      cells[2] > (1 << 20)) {
    fail("grid with a bad spacing or cell count");
  }
  const Vec3 origin(o[0], o[1], o[2]);
  Aabb domain;
  domain.extend(origin);
  domain.extend(origin + 4.0 * h * Vec3(cells[0], cells[1], cells[2]));
  Srg g(domain, h);
  if (g.cells() != cells || levels.size() != size_t(g.cell_count())) fail("grid cells do not match its levels");
  for (std::uint8_t l : levels) {
    if (l >= Srg::kLevels) fail("grid cell level out of range");
  }
  g.refine(levels);
  return g;
}

void put_values(BinaryWriter& out, const RegionalLevelSet::LevelValues& v) {
  for (const auto& level : v) out.put_vector(level);
}

RegionalLevelSet::LevelValues get_values(BinaryReader& in, const Srg* grid) {
  RegionalLevelSet::LevelValues v;
  for (int l = 0; l < Srg::kLevels; ++l) {
    v[l] = in.get_vector<RlsValue>();
    if (grid && v[l].size() != size_t(grid->node_count(l))) fail("level values do not match their grid");
  }
  return v;
}

void put_rls(BinaryWriter& out, const RegionalLevelSet& rls) {
  put_grid(out, rls.grid());
  put_values(out, rls.values());
  out.put(rls.options());
  out.put<std::uint64_t>(rls.regions().size());
  for (const RegionInfo& r : rls.regions()) {
    out.put(r.material);
    out.put_vector(r.adjacent);
    out.put(r.wrapping);
    out.put(r.wrapped_time);
    out.put(r.film);
    out.put<std::uint8_t>(r.attached);
  }
}

RegionalLevelSet get_rls(BinaryReader& in) {
  Srg grid = get_grid(in);
  RegionalLevelSet::LevelValues values = get_values(in, &grid);
  const auto options = in.get<RlsBandOptions>();
  const auto regions = in.get<std::uint64_t>();
  if (regions < 1 || regions > in.left()) fail("bad region count");
  Aabb domain;
  domain.extend(grid.origin());
  domain.extend(grid.origin() + grid.spacing(0) * Vec3(grid.cells()[0], grid.cells()[1], grid.cells()[2]));
  RegionalLevelSet rls(domain, grid.h(), options);
  for (std::uint64_t k = 0; k < regions; ++k) {
    const auto material = in.get<MaterialId>();
    if (material < 0 || is_region_surface(material)) fail("a region names no material");
    const int code = k == 0 ? 0 : rls.add_region(material);
    rls.region(code).material = material;
    rls.region(code).adjacent = in.get_vector<MaterialId>();
    rls.region(code).wrapping = in.get<MaterialId>();
    rls.region(code).wrapped_time = in.get<double>();
    rls.region(code).film = in.get<MaterialId>();
    rls.region(code).attached = in.get<std::uint8_t>() != 0;
  }
  for (const auto& level : values) {
    for (const RlsValue& v : level) {
      if (v.code < 0 || std::uint64_t(v.code) >= regions) fail("a node names a region that does not exist");
    }
  }
  rls.assign(std::move(grid), std::move(values));
  return rls;
}

}  // namespace

void SurfaceTracker::save_state(BinaryWriter& out) const {
  put_mesh(out, mesh_);
  out.put<std::uint8_t>(rls_.has_value());
  if (rls_) put_rls(out, *rls_);
  out.put<std::uint8_t>(memory_.grid != nullptr);
  if (memory_.grid) put_grid(out, *memory_.grid);
  put_values(out, memory_.field);
  const KeptSurface& kept = memory_.surface;
  out.put<std::uint8_t>(kept.has_positions);
  out.put<std::uint8_t>(kept.has_triangles);
  if (kept.has_positions) put_points(out, kept.positions);
  if (kept.has_triangles) out.put_vector(kept.triangles);
  out.put_map(ledger_.last());
  out.put_map(ledger_.booked());
  out.put(period_);
  out.put(substeps_);
  out.put(passes_);
  std::vector<Vec3> x, v;
  std::vector<double> radius;
  std::vector<MaterialId> material;
  for (const Particle& p : particles_) {
    x.push_back(p.position), v.push_back(p.velocity), radius.push_back(p.radius), material.push_back(p.material);
  }
  put_points(out, x);
  put_points(out, v);
  out.put_vector(radius);
  out.put_vector(material);
  out.put_map(reference_);
  out.put_vector(memory_.region_surfaces);
  out.put<std::uint8_t>(surfaces_in_s_);
  out.put<std::uint64_t>(region_surfaces_.size());
  for (const auto& [code, m] : region_surfaces_) {
    out.put(code);
    out.put(m.material);
    put_points(out, m.positions);
    out.put_vector(m.triangles);
  }
}

void SurfaceTracker::load_state(BinaryReader& in) {
  SurfaceMesh mesh = get_mesh(in);
  std::optional<RegionalLevelSet> rls;
  if (in.get<std::uint8_t>()) rls = get_rls(in);
  TopologyMemory memory;
  if (in.get<std::uint8_t>()) memory.grid = std::make_unique<Srg>(get_grid(in));
  memory.field = get_values(in, memory.grid.get());
  KeptSurface& kept = memory.surface;
  kept.has_positions = in.get<std::uint8_t>();
  kept.has_triangles = in.get<std::uint8_t>();
  if (kept.has_positions) kept.positions = get_points(in);
  if (kept.has_triangles) kept.triangles = in.get_vector<Triangle>();
  // Kept positions without kept triangles pair with S's triangles, so they number S's vertices.
  if (kept.has_positions && !kept.has_triangles && kept.positions.size() != size_t(mesh.vertex_count())) {
    fail("the kept positions do not match S");
  }
  if (kept.has_triangles) check_triangles(kept.triangles, kept.has_positions ? kept.positions.size() : mesh.positions().size());
  auto last = in.get_map<MaterialId, double>();
  auto booked = in.get_map<MaterialId, StageVolumes>();
  const auto period = in.get<double>();
  const auto substeps = in.get<int>(), passes = in.get<int>();
  const std::vector<Vec3> x = get_points(in), v = get_points(in);
  const auto radius = in.get_vector<double>();
  const auto material = in.get_vector<MaterialId>();
  if (v.size() != x.size() || radius.size() != x.size() || material.size() != x.size()) fail("particle lists of different lengths");
  auto reference = in.get_map<MaterialId, double>();
  memory.region_surfaces = in.get_vector<int>();
  // Saved between frames, after the tracker took the S+ out of S.
  if (in.get<std::uint8_t>() != 0) fail("S holds an S+ between frames");
  if (memory.region_surfaces.size() > size_t(kMaxRegionSurfaces)) fail("too many S+");
  const int regions = rls ? rls->region_count() : 0;
  for (int code : memory.region_surfaces) {
    if (code <= 0 || code >= regions) fail("an S+ names a region that does not exist");
  }
  std::map<int, MaterialMesh> surfaces;
  const auto surface_count = in.get<std::uint64_t>();
  if (surface_count > in.left()) fail("bad S+ count");
  for (std::uint64_t k = 0; k < surface_count; ++k) {
    const auto code = in.get<int>();
    if (code <= 0 || code >= regions) fail("an S+ names a region that does not exist");
    MaterialMesh& m = surfaces[code];
    m.material = in.get<MaterialId>();
    if (m.material != rls->region(code).material) fail("an S+ of another material than its region's");
    m.positions = get_points(in);
    m.triangles = in.get_vector<std::array<int, 3>>();
    for (const auto& t : m.triangles) {
      for (int v : t) {
        if (v < 0 || size_t(v) >= m.positions.size()) fail("an S+ triangle names a vertex that does not exist");
      }
    }
  }
  const auto check_materials = [](const std::vector<Triangle>& tris) {
    for (const Triangle& t : tris) {
      if (t.material < 0 || is_region_surface(t.material)) fail("a triangle of S names no material");
    }
  };
  check_materials(mesh.triangles());
  check_materials(kept.triangles);
  for (const auto& level : memory.field) {
    for (const RlsValue& v : level) {
      if (is_region_surface(v.code)) fail("the pass's field names no material");
    }
  }
  std::vector<Particle> particles(x.size());
  for (size_t i = 0; i < x.size(); ++i) particles[i] = {x[i], v[i], radius[i], material[i]};
  mesh_ = std::move(mesh);
  rls_ = std::move(rls);
  memory_ = std::move(memory);
  ledger_.restore(std::move(last), std::move(booked));
  period_ = period;
  substeps_ = substeps;
  passes_ = passes;
  pending_ = {};
  particles_ = std::move(particles);
  reference_ = std::move(reference);
  region_surfaces_ = std::move(surfaces);
  surfaces_in_s_ = false;
  particle_stats_ = {};
}

}  // namespace meniscus::tracker
