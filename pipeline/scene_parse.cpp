// Scene file v1 parser and validator. Keys map one to one onto SceneDesc and the Options
// structs it carries; scenes/SCHEMA.md documents each with its type, default and range.
#include "pipeline/scene_parse.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include "pipeline/json_reader.hpp"
#include "pipeline/memory_estimate.hpp"
#include "pipeline/simulation_keys.hpp"

namespace meniscus::pipeline {
namespace {

constexpr int kMinResolution = 8;
constexpr int kMaxResolution = 8192;

Range unit_interval() { return {0.0, 1.0, false}; }

// Letters, digits, '_', '-' and '.', not "." or "..": a name that can name a file or folder of
// the output. A loop, not std::regex, whose matcher recurses once per character (a long name
// overflowed the stack: tests/regressions/long_scene_name.bad.json).
bool is_file_name(const std::string& name) {
  const auto allowed = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'; };
  return !name.empty() && name != "." && name != ".." && std::all_of(name.begin(), name.end(), allowed);
}

std::string gib(std::uint64_t bytes) {
  std::ostringstream s;
  s.precision(3);
  s << bytes / double(1ull << 30) << " GiB";
  return s.str();
}

std::vector<std::string> material_names(const SceneDesc& s) {
  std::vector<std::string> out;
  for (const auto& m : s.materials) out.push_back(m.name);
  return out;
}

void parse_materials(ObjectReader& top, SceneDesc& scene, Diagnostics& diag) {
  const Json* arr = top.array("materials");
  if (!arr) {
    if (!top.has("materials")) top.error("materials", "missing; expected an array of materials");
    return;
  }
  int next_liquid = tracker::kFirstLiquid;
  bool have_air = false;
  for (size_t i = 0; i < arr->size(); ++i) {
    ObjectReader r(&(*arr)[i], top.pointer_of("materials") + "/" + std::to_string(i), diag);
    if (!r.valid()) continue;
    MaterialDesc m;
    m.name = r.required_string("name").value_or("");
    if (!m.name.empty() && !is_file_name(m.name)) {
      r.error("name", echo_value(m.name) + ": expected letters, digits, '_', '-' or '.', since it names mesh files");
    }
    const std::string kind = r.choice("kind", {"liquid", "air", "solid"}, "liquid");
    m.kind = kind == "air" ? MaterialKind::air : kind == "solid" ? MaterialKind::solid : MaterialKind::liquid;
    m.density = r.number("density", default_density(m.kind), positive());
    m.color = r.vec3("color", m.color, unit_interval());
    m.ior = r.number("ior", m.kind == MaterialKind::air ? 1.0 : m.kind == MaterialKind::solid ? 1.5 : 1.33,
                     {1.0, 4.0, false});
    m.opacity = r.number("opacity", 1.0, unit_interval());
    const std::string surface =
        r.choice("surface", {"dielectric", "diffuse"}, m.kind == MaterialKind::solid ? "diffuse" : "dielectric");
    m.surface = surface == "diffuse" ? render::SurfaceKind::diffuse : render::SurfaceKind::dielectric;
    m.albedo = r.vec3("albedo", m.color, unit_interval());
    m.attenuation_color = r.vec3("attenuation_color", m.attenuation_color, {1e-4, 1.0, false});
    m.attenuation_distance = r.number("attenuation_distance", 0.0, non_negative());
    // Solids win overlaps with liquids (a liquid mesh touching a glass wall), then later liquids.
    m.priority = r.integer("priority", m.kind == MaterialKind::solid ? 100 : static_cast<int>(scene.materials.size()) + 1,
                           -1000, 1000);
    r.finish();
    if (!m.name.empty() && scene.find_material(m.name)) {
      r.error("name", "duplicate material name " + echo_value(m.name));
    }
    if (m.kind == MaterialKind::air) {
      if (have_air) r.error("kind", "a second air material; a scene has at most one");
      have_air = true;
      m.id = tracker::kAir;
    } else if (m.kind == MaterialKind::solid) {
      m.id = tracker::kSolid;
    } else if (next_liquid == tracker::kRegionSurface) {
      r.error("kind", "one liquid too many; a scene has at most " +
                          std::to_string(tracker::kRegionSurface - tracker::kFirstLiquid) + " liquids");
    } else {
      m.id = next_liquid++;
    }
    scene.materials.push_back(m);
  }
  if (next_liquid == tracker::kFirstLiquid && !arr->empty()) {
    top.error("materials", "no liquid material; expected at least one of kind \"liquid\"");
  }
  if (!have_air) {
    MaterialDesc air;
    air.name = "air";
    air.kind = MaterialKind::air;
    air.density = default_density(MaterialKind::air);
    air.ior = 1.0;
    air.id = tracker::kAir;
    if (!scene.find_material("air")) scene.materials.push_back(air);
  }
}

void check_inside_domain(ObjectReader& r, const std::string& key, const Aabb& box, const Aabb& domain) {
  if (domain.empty() || box.empty()) return;
  const double tol = 1e-9 * domain.size().maxCoeff();
  if ((box.min.array() < domain.min.array() - tol).any() || (box.max.array() > domain.max.array() + tol).any()) {
    r.error(key, "body extends outside the domain; expected it to fit inside domain min/max");
  }
}

// The body's material and representation; returns the material (null if unknown).
const MaterialDesc* parse_body_material(ObjectReader& r, const SceneDesc& scene, BodyDesc& b) {
  const MaterialDesc* body_material = nullptr;
  if (auto name = r.required_string("material")) {
    body_material = scene.find_material(*name);
    if (!body_material) {
      const std::string guess = suggest(*name, material_names(scene));
      r.error("material", "unknown material " + echo_value(*name) +
                              (guess.empty() ? "" : "; did you mean " + echo_value(guess) + "?"));
    } else {
      b.material = static_cast<int>(body_material - scene.materials.data());
    }
  }
  if (r.choice("representation", {"mesh", "rls"}, "mesh") == "rls") {
    b.representation = Representation::rls;
    if (body_material && body_material->kind != MaterialKind::liquid && body_material->kind != MaterialKind::air) {
      r.error("representation", "\"rls\" regions are liquids or air (bubbles); material " + echo_value(body_material->name) + " is not");
    }
  }
  return body_material;
}

Aabb parse_round_body(ObjectReader& r, const std::string& shape, BodyDesc& b) {
  b.shape = shape == "sphere" ? BodyShape::sphere : shape == "hemisphere" ? BodyShape::hemisphere : BodyShape::slotted_sphere;
  b.center = r.required_vec3("center").value_or(Vec3::Zero());
  b.radius = r.required_number("radius", positive()).value_or(0.0);
  if (b.shape == BodyShape::slotted_sphere) {
    b.slot_width = r.required_number("slot_width", positive()).value_or(0.0);
    b.slot_depth = r.required_number("slot_depth", positive()).value_or(0.0);
    if (b.radius > 0 && (b.slot_width >= 2 * b.radius || b.slot_depth >= 2 * b.radius)) {
      r.error("slot_depth", "expected slot_width and slot_depth below the diameter");
    }
  }
  Aabb bounds;
  if (b.radius > 0) {
    bounds.extend(b.center - Vec3(b.radius, b.shape == BodyShape::hemisphere ? 0.0 : b.radius, b.radius));
    bounds.extend(b.center + Vec3::Constant(b.radius));
  }
  return bounds;
}

// The optional wave on a body's face at one height (box, layer, cylinder).
void parse_perturb(ObjectReader& r, BodyDesc& b) {
  ObjectReader p = r.object("perturb");
  if (!p.valid()) return;
  b.perturb_height = p.required_number("height").value_or(0.0);
  b.perturb_amplitude = p.required_number("amplitude").value_or(0.0);
  b.perturb_wavelength = p.required_number("wavelength", positive()).value_or(1.0);
  p.finish();
}

Aabb parse_box_body(ObjectReader& r, const std::string& shape, const Aabb& domain, BodyDesc& b) {
  Aabb bounds;
  if (shape == "box") {
    b.shape = BodyShape::box;
    auto lo = r.required_vec3("min"), hi = r.required_vec3("max");
    if (lo && hi) {
      if (((*hi - *lo).array() <= 0).any()) {
        r.error("max", "expected max > min on every axis");
      } else {
        b.min = *lo, b.max = *hi;
        bounds.extend(b.min), bounds.extend(b.max);
      }
    }
  } else {
    b.shape = BodyShape::layer;
    if (auto y = r.required_number("height")) {
      if (!domain.empty() && !(*y > domain.min.y() && *y <= domain.max.y())) {
        r.error("height", "expected a height inside the domain, in (" + std::to_string(domain.min.y()) + ", " +
                              std::to_string(domain.max.y()) + "]");
      }
      b.height = *y;
    }
  }
  parse_perturb(r, b);
  return bounds;
}

Aabb parse_lathe_body(ObjectReader& r, const std::string& shape, BodyDesc& b) {
  b.shape = shape == "cylinder" ? BodyShape::cylinder : BodyShape::glass;
  b.center = r.required_vec3("center").value_or(Vec3::Zero());
  b.radius = r.required_number("radius", positive()).value_or(0.0);
  b.height = r.required_number("height", positive()).value_or(0.0);
  if (b.shape == BodyShape::glass) {
    b.wall = r.required_number("wall", positive()).value_or(0.0);
    b.base = r.required_number("base", positive()).value_or(0.0);
    if (b.radius > 0 && (b.wall >= b.radius || b.base >= b.height)) r.error("wall", "expected wall < radius and base < height");
  } else {
    parse_perturb(r, b);
  }
  Aabb bounds;
  if (b.radius > 0 && b.height > 0) {
    bounds.extend(b.center - Vec3(b.radius, 0, b.radius));
    bounds.extend(b.center + Vec3(b.radius, b.height, b.radius));
  }
  return bounds;
}

// Two spheres joined by a neck; the double bulb is the container around such a cavity.
Aabb parse_bulb_body(ObjectReader& r, const std::string& shape, const MaterialDesc* material, BodyDesc& b) {
  const bool container = shape == "double_bulb";
  b.shape = container ? BodyShape::double_bulb : BodyShape::dumbbell;
  b.center = r.required_vec3("center").value_or(Vec3::Zero());
  b.radius = r.required_number("radius", positive()).value_or(0.0);
  b.height = r.required_number("height", positive()).value_or(0.0);
  b.neck = r.required_number("neck", positive()).value_or(0.0);
  if (container) b.wall = r.required_number("wall", positive()).value_or(0.0);
  if (b.radius > 0 && b.neck > b.radius) r.error("neck", "expected neck <= radius");
  if (container && material && material->kind != MaterialKind::solid) {
    r.error("shape", "a double_bulb is a container; expected a solid material, not " + echo_value(material->name));
  }
  const double reach = b.radius + b.wall;
  Aabb bounds;
  bounds.extend(b.center - Vec3(reach, 0.5 * b.height + reach, reach));
  bounds.extend(b.center + Vec3(reach, 0.5 * b.height + reach, reach));
  return bounds;
}

void parse_bodies(ObjectReader& top, SceneDesc& scene, Diagnostics& diag, const std::filesystem::path& base) {
  const Json* arr = top.array("bodies");
  if (!arr) {
    if (!top.has("bodies")) top.error("bodies", "missing; expected an array of bodies");
    return;
  }
  for (size_t i = 0; i < arr->size(); ++i) {
    const std::string ptr = top.pointer_of("bodies") + "/" + std::to_string(i);
    ObjectReader r(&(*arr)[i], ptr, diag);
    if (!r.valid()) continue;
    BodyDesc b;
    b.pointer = ptr;
    const auto shape =
        r.required_choice("shape", {"sphere", "box", "layer", "mesh", "slotted_sphere", "cylinder", "glass", "double_bulb",
                                   "dumbbell", "hemisphere"});
    const MaterialDesc* material = parse_body_material(r, scene, b);
    b.edge_length = r.number("edge_length", 0.0, non_negative());
    b.start = r.number("start", 0.0, non_negative());
    if (b.start > 0 && material && material->kind != MaterialKind::liquid) {
      r.error("start", "a body that appears later is a liquid body; expected 0 for this one");
    }
    Aabb bounds;
    if (shape == "sphere" || shape == "slotted_sphere" || shape == "hemisphere") {
      bounds = parse_round_body(r, *shape, b);
    } else if (shape == "box" || shape == "layer") {
      bounds = parse_box_body(r, *shape, scene.domain, b);
    } else if (shape == "cylinder" || shape == "glass") {
      bounds = parse_lathe_body(r, *shape, b);
    } else if (shape == "double_bulb" || shape == "dumbbell") {
      bounds = parse_bulb_body(r, *shape, material, b);
    } else if (shape == "mesh") {
      b.shape = BodyShape::mesh;
      if (auto f = r.required_string("file")) b.file = (base / *f).lexically_normal();
      b.scale = r.number("scale", 1.0, positive());
      b.translate = r.vec3("translate", Vec3::Zero());
    }
    if (shape) r.finish();  // with an unknown shape, its keys would only add noise
    if ((b.shape == BodyShape::glass || b.shape == BodyShape::double_bulb) && b.representation == Representation::rls) {
      r.error("representation", "\"rls\" is for liquid bodies; a glass needs \"mesh\"");
    }
    check_inside_domain(r, shape == "box" ? "max" : "center", bounds, scene.domain);
    scene.bodies.push_back(b);
  }
  if (arr->empty()) top.error("bodies", "empty; expected at least one body");
}

void parse_velocity(ObjectReader& top, SceneDesc& scene, Diagnostics& diag) {
  ObjectReader r = top.object("velocity");
  if (!r.valid()) {
    if (!top.has("velocity")) top.error("velocity", "missing; expected an object with a \"type\"");
    return;
  }
  VelocityDesc& v = scene.velocity;
  const auto type = r.required_choice("type", {"rotation", "enright", "curl_noise", "zones", "fluid"});
  const Vec3 c = scene.domain.empty() ? Vec3::Zero() : scene.domain.center();
  if (type == "rotation") {
    v.type = VelocityType::rotation;
    v.center = r.vec3("center", c);
    v.axis = r.vec3("axis", Vec3(0, 1, 0));
    if (v.axis.norm() == 0) r.error("axis", "expected a non-zero axis");
    v.period = r.number("period", 1.0, positive());
  } else if (type == "enright") {
    v.type = VelocityType::enright;
    v.period = r.number("period", 3.0, positive());
  } else if (type == "curl_noise") {
    v.type = VelocityType::curl_noise;
    auto& o = v.curl_noise;
    o.seed = static_cast<std::uint64_t>(r.integer("seed", 1, 0, std::numeric_limits<int>::max()));
    o.scale = r.number("scale", o.scale, positive());
    o.amplitude = r.number("amplitude", o.amplitude, non_negative());
    o.modes = r.integer("modes", o.modes, 1, 1024);
    o.boundary_width = r.number("boundary_width", o.boundary_width, positive());
    o.time_frequency = r.number("time_frequency", o.time_frequency, non_negative());
  } else if (type == "zones") {
    v.type = VelocityType::zones;
    const Json* zones = r.array("zones");
    if (!zones || zones->empty()) r.error("zones", "expected a non-empty array of zones");
    for (size_t i = 0; zones && i < zones->size(); ++i) {
      ObjectReader z(&(*zones)[i], r.pointer_of("zones") + "/" + std::to_string(i), diag);
      if (!z.valid()) continue;
      fluid::FlowZone fz;
      fz.box.extend(z.vec3("min", scene.domain.min));
      fz.box.extend(z.vec3("max", scene.domain.max));
      fz.start = z.number("start", 0.0, non_negative());
      fz.end = z.number("end", 1e30, non_negative());
      if (fz.end <= fz.start) z.error("end", "expected end > start");
      fz.velocity = z.vec3("velocity", Vec3::Zero());
      fz.center = z.vec3("center", fz.box.center());
      fz.axis = z.vec3("axis", Vec3(0, 1, 0));
      if (fz.axis.norm() == 0) z.error("axis", "expected a non-zero axis");
      fz.rate = z.number("rate", 0.0);
      z.finish();
      v.zones.push_back(fz);
    }
  } else if (type == "fluid") {
    v.type = VelocityType::fluid;
    auto& o = v.fluid;
    v.fluid_resolution = r.integer("resolution", 0, 0, 2048);
    if (v.fluid_resolution != 0 && v.fluid_resolution < 8) {
      r.error("resolution", std::to_string(v.fluid_resolution) + " is too coarse; expected 0 (half the scene's) or 8..2048");
    } else if (!scene.domain.empty()) {
      const int res = scene.fluid_resolution();
      const std::uint64_t need = estimate_fluid_bytes(scene.domain, res);
      const std::uint64_t have = available_memory_bytes();
      if (need > have) {
        r.error("resolution", "a fluid grid of " + std::to_string(res) + " would need about " + gib(need) + " but " +
                                  gib(have) + " is available; expected a lower resolution");
      }
    }
    o.gravity = r.vec3("gravity", o.gravity);
    v.open_top = r.boolean("open_top", v.open_top);
    v.volume_control = r.number("volume_control", v.volume_control, non_negative());
    o.cfl = r.number("cfl", o.cfl, {0.0, 10.0, true});
    o.cfl_air = r.boolean("cfl_air", o.cfl_air);
    o.band_blocks = r.integer("band_blocks", o.band_blocks, 1, 8);
    o.surface_layers = r.integer("surface_layers", o.surface_layers, 0, 16);
    o.advection.bfecc = r.choice("advection", {"bfecc", "semi_lagrangian"}, "bfecc") == "bfecc";
    o.pressure.tolerance = r.number("pressure_tolerance", 1e-6, {0.0, 0.1, true});
    o.pressure.max_iterations = r.integer("pressure_iterations", o.pressure.max_iterations, 1, 100000);
    if (const Json* forces = r.array("forces")) {
      for (size_t i = 0; i < forces->size(); ++i) {
        ObjectReader f(&(*forces)[i], r.pointer_of("forces") + "/" + std::to_string(i), diag);
        if (!f.valid()) continue;
        const auto kind = f.required_choice("type", {"rotation"});
        fluid::ForceField ff;
        ff.center = f.vec3("center", c);
        ff.axis = f.vec3("axis", Vec3(0, 1, 0));
        if (ff.axis.norm() == 0) f.error("axis", "expected a non-zero axis");
        ff.strength = f.number("strength", 0.0);
        ff.start = f.number("start", 0.0, non_negative());
        ff.end = f.number("end", 1e30, non_negative());
        if (ff.end <= ff.start) f.error("end", "expected end > start");
        if (kind) f.finish();
        o.forces.push_back(ff);
      }
    }
    o.gravity_start = r.number("gravity_start", 0.0, non_negative());
  }
  if (type) r.finish();
}

void parse_time(ObjectReader& top, SceneDesc& scene) {
  ObjectReader r = top.object("time");
  TimeDesc& t = scene.time;
  t.fps = r.number("fps", t.fps, {0.0, 10000.0, true});
  t.frames = r.integer("frames", t.frames, 1, 1000000);
  t.substeps = r.integer("substeps", t.substeps, 1, 100000);
  t.cfl = r.number("cfl", 0.0, non_negative());
  r.finish();
}

// A later body needs its scene to run past its start.
void check_later_bodies(const SceneDesc& scene, Diagnostics& diag) {
  if (!(scene.time.fps > 0) || scene.time.frames < 1) return;
  const int last = scene.time.frames - 1;
  for (const BodyDesc& b : scene.bodies) {
    if (b.start > 0 && b.start_frame(scene.time.fps) > last) {
      diag.error(b.pointer + "/start", format_number(b.start) + " s is after the scene's last frame (" +
                                           format_number(last / scene.time.fps) + " s); expected at most that");
    }
  }
}

void parse_tracker(ObjectReader& top, SceneDesc& scene) {
  ObjectReader r = top.object("tracker");
  TrackerDesc& t = scene.tracker;
  // A fluid's volume control gives erased liquid back where the liquid is: no droplets for it,
  // and tangled sheets on the 2h cells (contoured on the h cells, they disturbed the free
  // surface at the glass in bench/cocktail_turnover.py: top area within 3.7%, against 1.0%).
  if (scene.velocity.type == VelocityType::fluid && scene.velocity.volume_control > 0) {
    t.options.topology_options.shed_erased = 0;
    t.options.topology_options.tangled_on_h = false;
  }
  const std::string scheme = r.choice("rls_scheme", {"bfecc", "sl_linear", "sl_cubic"}, "bfecc");
  t.options.rls_advection.scheme = scheme == "sl_linear" ? tracker::RlsScheme::sl_linear
                                   : scheme == "sl_cubic" ? tracker::RlsScheme::sl_cubic
                                                          : tracker::RlsScheme::bfecc;
  t.rls_band.band = r.number("rls_band", t.rls_band.band, {1.0, 16.0, false});
  t.options.rls_redistance = r.boolean("rls_redistance", t.options.rls_redistance);
  t.options.sample_flux = r.boolean("sample_flux", t.options.sample_flux);
  t.options.h = scene.h();
  auto& q = t.options.quality;
  ObjectReader qr = r.object("quality");
  if (qr.valid()) {
    t.options.mesh_quality = qr.boolean("enabled", true);
    q.min_edge = qr.number("min_edge", q.min_edge, {0.0, 10.0, false});
    q.max_edge = qr.number("max_edge", q.max_edge, {0.0, 100.0, true});
    if (q.max_edge < 2 * q.min_edge) qr.error("max_edge", "expected max_edge >= 2 min_edge (a split edge must not be collapsible)");
    q.feature_angle = qr.number("feature_angle", q.feature_angle, {0.0, 180.0, false});
    q.max_volume_change = qr.number("max_volume_change", q.max_volume_change, non_negative());
    q.smoothing = qr.number("smoothing", q.smoothing, {0.0, 1.0, false});
    q.passes = qr.integer("passes", q.passes, 0, 100);
    qr.finish();
  }
  ObjectReader tr = r.object("topology");
  if (tr.valid()) {
    t.options.topology = tr.boolean("enabled", true);
    t.options.topology_every_substeps = tr.integer("every_substeps", 0, 0, 1000000);
    auto& to = t.options.topology_options;
    to.band = tr.number("band", to.band, {2.0, 32.0, false});
    to.remesh.max_growth = tr.integer("max_growth", to.remesh.max_growth, 0, 1000);
    to.remesh.fill_holes = tr.boolean("fill_holes", to.remesh.fill_holes);
    to.remesh.max_volume_change = tr.number("max_volume_change", to.remesh.max_volume_change, {0.0, 1.0, false});
    to.rupture_thickness = tr.number("rupture_thickness", to.rupture_thickness, {0.0, 2.0, false});
    to.shed_erased = tr.number("shed_erased", to.shed_erased, {0.0, 1.0, false});
    to.mark_crossings = tr.boolean("mark_crossings", to.mark_crossings);
    to.type2_on_h = tr.boolean("type2_on_h", to.type2_on_h);
    to.keep_regions = tr.boolean("keep_regions", to.keep_regions);
    ObjectReader sr = tr.object("tangled_sheets");
    if (sr.valid()) {
      to.tangled_on_h = sr.boolean("enabled", to.tangled_on_h);
      to.tangled.reach = sr.number("reach", to.tangled.reach, {0.5, 16.0, false});
      to.tangled.crossings = sr.integer("crossings", to.tangled.crossings, 2, 16);
      to.tangled.medial = sr.number("medial", to.tangled.medial, {0.25, 8.0, false});
      to.tangled.max_vertices = sr.integer("max_vertices", to.tangled.max_vertices, 1, 10000000);
      to.tangled.near_air = sr.boolean("near_air", to.tangled.near_air);
      sr.finish();
    }
    t.options.rupture_droplets = tr.boolean("rupture_droplets", t.options.rupture_droplets);
    t.options.restore_volume = tr.boolean("restore_volume", t.options.restore_volume);
    t.options.restore_drift = tr.boolean("restore_drift", t.options.restore_drift);
    tr.finish();
  }
  ObjectReader pr = r.object("particles");
  if (pr.valid()) {
    auto& p = t.options.particles;
    p.enabled = pr.boolean("enabled", p.enabled);
    p.drag = pr.number("drag", p.drag, {0.0, 1e6, false});
    p.max_volume = pr.number("max_volume", p.max_volume, {0.0, 1e6, false});
    pr.finish();
  }
  t.representation = r.choice("representation", {"mesh", "rls"}, "mesh") == "rls" ? Representation::rls
                                                                                 : Representation::mesh;
  ObjectReader ir = r.object("interconversion");
  if (ir.valid()) {
    auto& c = t.options.interconversion;
    c.enabled = ir.boolean("enabled", c.enabled);
    c.max_volume = ir.number("max_volume", c.max_volume, {0.0, 1e9, false});
    c.min_feature = ir.number("min_feature", c.min_feature, {0.0, 1e6, false});
    c.max_area = ir.number("max_area", c.max_area, {0.0, 1e9, false});
    c.wrapped_by_gas_to_mesh = ir.boolean("wrapped_by_gas_to_mesh", c.wrapped_by_gas_to_mesh);
    c.near = ir.number("near", c.near, {0.0, 1e3, false});
    if (c.enabled && t.representation == Representation::rls) {
      ir.error("enabled", "interconversion needs meshes; expected false with \"representation\": \"rls\"");
    }
    ir.finish();
  }
  ObjectReader wr = r.object("wrapping");
  if (wr.valid()) {
    t.options.wrapping = wr.boolean("enabled", true);
    t.options.wrap_lifetime = wr.number("lifetime", 0.0, {0.0, 1e6, false});
    wr.finish();
  }
  r.finish();
}

void parse_camera(ObjectReader& top, SceneDesc& scene) {
  render::Camera& c = scene.camera;
  if (!scene.domain.empty()) {
    const Vec3 mid = scene.domain.center(), size = scene.domain.size();
    c.look_at = mid.cast<float>();
    c.position = (mid + Vec3(0.0, 0.45 * size.y(), 2.2 * size.maxCoeff())).cast<float>();
  }
  ObjectReader r = top.object("camera");
  c.position = r.vec3("position", c.position.cast<double>()).cast<float>();
  c.look_at = r.vec3("look_at", c.look_at.cast<double>()).cast<float>();
  c.up = r.vec3("up", c.up.cast<double>()).cast<float>();
  c.fov_deg = static_cast<float>(r.number("fov", c.fov_deg, {0.0, 179.0, true}));
  r.finish();
  const render::Vec3f f = c.look_at - c.position;
  if (f.norm() == 0.0f) {
    top.error("camera", "position and look_at coincide; expected distinct points");
  } else if (c.up.norm() == 0.0f || f.normalized().cross(c.up.normalized()).norm() < 1e-4f) {
    top.error("camera", "up is zero or parallel to the view direction; expected another up");
  }
}

void parse_environment(ObjectReader& top, SceneDesc& scene, const std::filesystem::path& base) {
  ObjectReader r = top.object("environment");
  auto& e = scene.environment;
  e.background = r.vec3("background", e.background.cast<double>(), unit_interval()).cast<float>();
  e.light_direction = r.vec3("light_direction", e.light_direction.cast<double>()).cast<float>();
  if (e.light_direction.norm() == 0.0f) r.error("light_direction", "expected a non-zero direction");
  e.uniform = r.choice("sky", {"analytic", "uniform"}, "analytic") == "uniform";
  e.uniform_radiance = r.vec3("uniform_radiance", e.uniform_radiance.cast<double>(), non_negative()).cast<float>();
  e.sky_intensity = static_cast<float>(r.number("sky_intensity", e.sky_intensity, non_negative()));
  e.sun_radiance = r.vec3("sun_radiance", e.sun_radiance.cast<double>(), non_negative()).cast<float>();
  e.sun_angle_deg = static_cast<float>(r.number("sun_angle", e.sun_angle_deg, {0.01, 30.0, false}));
  if (r.has("map")) {
    if (auto file = r.required_string("map")) {
      const std::filesystem::path path = (base / *file).lexically_normal();
      std::ifstream in(path, std::ios::binary);
      if (!in || !std::filesystem::is_regular_file(path)) {
        r.error("map", echo_path(path.string()) + ": environment map not found");
      } else {
        try {
          e.map = std::make_shared<const render::RadianceImage>(
              render::decode_hdr({std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()}));
        } catch (const std::exception& ex) {
          r.error("map", echo_path(path.string()) + ": " + ex.what());
        }
      }
    }
  } else {
    r.string("map", "");  // known key
  }
  e.map_intensity = static_cast<float>(r.number("map_intensity", e.map_intensity, non_negative()));
  ObjectReader g = r.object("ground");
  if (g.valid()) {
    e.ground = true;
    e.ground_height = static_cast<float>(g.number("height", 0.0));
    e.ground_albedo = g.vec3("albedo", e.ground_albedo.cast<double>(), unit_interval()).cast<float>();
    g.finish();
  }
  r.finish();
}

void parse_output(ObjectReader& top, SceneDesc& scene) {
  ObjectReader r = top.object("output");
  OutputDesc& o = scene.output;
  o.preview = r.boolean("preview", o.preview);
  o.meshes = r.boolean("meshes", o.meshes);
  ObjectReader ex = r.object("export");
  if (ex.valid()) {
    ExportDesc& e = o.exports;
    e.glb = ex.boolean("glb", e.glb);
    e.vdb = ex.boolean("vdb", e.vdb);
    e.solids = ex.boolean("solids", e.solids);
    e.normals = ex.boolean("normals", e.normals);
    e.velocity = ex.boolean("velocity", e.velocity);
    e.up_axis = ex.choice("up_axis", {"y", "z"}, "y") == "z" ? UpAxis::z : UpAxis::y;
    const std::string mode = ex.choice("interface", {"coincident", "overlap", "gap", "interfaces"}, "coincident");
    e.interface = mode == "overlap" ? InterfaceMode::overlap : mode == "gap" ? InterfaceMode::gap
                : mode == "interfaces" ? InterfaceMode::interfaces : InterfaceMode::coincident;
    e.offset = ex.number("offset", e.offset, {0.0, 0.5, true});
    e.vdb_voxel = ex.number("vdb_voxel", e.vdb_voxel, {0.25, 16.0, false});
    e.vdb_half_width = ex.number("vdb_half_width", e.vdb_half_width, {1.0, 32.0, false});
    ex.finish();
  }
  if (auto size = r.numbers("image_size", 2, {16.0, 8192.0, false})) {
    if ((*size)[0] != std::floor((*size)[0]) || (*size)[1] != std::floor((*size)[1])) {
      r.error("image_size", "expected two integers [width, height]");
    } else {
      o.preview_options.width = static_cast<int>((*size)[0]);
      o.preview_options.height = static_cast<int>((*size)[1]);
    }
  }
  o.preview_options.samples = r.integer("samples", o.preview_options.samples, 1, 16);
  o.preview_options.wireframe = r.boolean("wireframe", o.preview_options.wireframe);
  ObjectReader tt = r.object("turntable");
  if (tt.valid()) {
    o.turntable_frames = tt.integer("frames", 36, 1, 100000);
    o.turntable_frame = tt.integer("frame", 0, 0, std::max(0, scene.time.frames - 1));
    o.turntable_path_traced = tt.choice("renderer", {"preview", "render"}, "preview") == "render";
    tt.finish();
  }
  ObjectReader cp = r.object("checkpoint");
  if (cp.valid()) {
    o.checkpoint_every = cp.integer("every", o.checkpoint_every, 0, 1000000);
    o.checkpoint_keep_all = cp.boolean("keep_all", o.checkpoint_keep_all);
    cp.finish();
  }
  ObjectReader pt = r.object("render");
  if (pt.valid()) {
    auto& p = o.render_options;
    o.render = pt.boolean("enabled", true);
    p.width = o.preview_options.width, p.height = o.preview_options.height;
    if (auto size = pt.numbers("image_size", 2, {16.0, 8192.0, false})) {
      p.width = static_cast<int>((*size)[0]), p.height = static_cast<int>((*size)[1]);
    }
    p.spp = pt.integer("spp", p.spp, 1, 1 << 20);
    p.max_depth = pt.integer("max_depth", p.max_depth, 1, 1024);
    p.seed = static_cast<std::uint64_t>(pt.integer("seed", 1, 0, std::numeric_limits<int>::max()));
    p.exposure = static_cast<float>(pt.number("exposure", p.exposure, positive()));
    o.render_hdr = pt.boolean("hdr", false);
    o.render_progressive = pt.boolean("progressive", false);
    pt.finish();
  }
  r.finish();
}

}  // namespace

const MaterialDesc* SceneDesc::find_material(const std::string& n) const {
  for (const auto& m : materials) {
    if (m.name == n) return &m;
  }
  return nullptr;
}

namespace {

void apply_overrides(Json& json, const SceneOverrides& o) {
  if (!json.is_object()) return;
  if (o.resolution > 0) {
    const auto old = json.find("resolution");
    const auto velocity = json.find("velocity");
    if (old != json.end() && old->is_number() && old->get<double>() > 0 && velocity != json.end() &&
        velocity->is_object() && velocity->contains("resolution") && (*velocity)["resolution"].is_number() &&
        (*velocity)["resolution"].get<double>() > 0) {
      const double scaled = (*velocity)["resolution"].get<double>() * o.resolution / old->get<double>();
      (*velocity)["resolution"] = std::max(8, static_cast<int>(std::lround(scaled)));
    }
    json["resolution"] = o.resolution;
  }
  if (o.image_width > 0 && o.image_height > 0) {
    if (!json.contains("output") || !json["output"].is_object()) json["output"] = Json::object();
    Json& out = json["output"];
    out["image_size"] = {o.image_width, o.image_height};
    if (out.contains("render") && out["render"].is_object()) out["render"]["image_size"] = {o.image_width, o.image_height};
  }
}

}  // namespace

SceneDesc parse_scene(const std::string& text, const std::string& source,
                      const std::filesystem::path& base_dir, const SceneOverrides& overrides) {
  Json json = parse_json_text(text, source);
  apply_overrides(json, overrides);
  Diagnostics diag(source);
  SceneDesc scene;
  ObjectReader top(&json, "", diag);
  if (!top.valid()) diag.throw_if_any();

  top.integer("version", 1, 1, 1);
  if (auto name = top.required_string("name")) {
    if (!is_file_name(*name)) {
      top.error("name", "expected letters, digits, '_', '-' or '.', since it names the output folder");
    } else {
      scene.name = *name;
    }
  }
  ObjectReader dom = top.object("domain");
  if (!dom.valid() && !top.has("domain")) top.error("domain", "missing; expected {\"min\": [x,y,z], \"max\": [x,y,z]}");
  auto lo = dom.required_vec3("min"), hi = dom.required_vec3("max");
  dom.finish();
  if (lo && hi) {
    if (((*hi - *lo).array() <= 0).any()) {
      dom.error("max", "expected max > min on every axis");
    } else {
      scene.domain.extend(*lo);
      scene.domain.extend(*hi);
    }
  }
  if (auto res = top.required_integer("resolution", kMinResolution, kMaxResolution)) {
    scene.resolution = *res;
    if (!scene.domain.empty()) {
      const std::uint64_t need = estimate_grid_bytes(scene.domain, *res);
      const std::uint64_t have = available_memory_bytes();
      if (need > have) {
        top.error("resolution", std::to_string(*res) + " would need about " + gib(need) +
                                    " for the grids but " + gib(have) +
                                    " is available; expected a lower resolution");
      }
    }
  }
  parse_materials(top, scene, diag);
  parse_bodies(top, scene, diag, base_dir);
  parse_velocity(top, scene, diag);
  parse_time(top, scene);
  parse_tracker(top, scene);
  check_later_bodies(scene, diag);
  parse_camera(top, scene);
  parse_environment(top, scene, base_dir);
  parse_output(top, scene);
  top.finish();
  diag.throw_if_any();
  scene.simulation_keys = simulation_keys(json, base_dir);
  return scene;
}

SceneDesc load_scene(const std::filesystem::path& file, const SceneOverrides& overrides) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open scene file: " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  SceneDesc s = parse_scene(ss.str(), file.string(), file.parent_path(), overrides);
  s.source = file;
  return s;
}

}  // namespace meniscus::pipeline
