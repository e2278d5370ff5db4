// Seeded stress runs of the full mesh tracker (issue 18, "Reliability lane"): N scenes of 3 to
// 9 liquids (spheres, boxes and dumbbells, some touching) through curl noise, the Enright field
// or kinematic zones that push them together and pull them apart, with the topology and quality
// passes and a validation after every pass. Prints runs completed, passes, defects by kind,
// the deepest overlap and the per-material volume change, and writes the first failing run as
// a scene for tests/regressions/ (it replays with meniscus run --check).
// A defect ends its run. A liquid that loses more than 20% in a divergence-free flow (curl
// noise, Enright) fails the run too, but the run goes on, so defects are counted over every
// pass; --losses-reported-only leaves losses out of the exit status (CI: defects only, while
// the thin sheets that type-1 remeshing erases are not yet converted to RLS). --rls makes one
// sphere in three an RLS region (the coupling contours it into S where it meets S) and
// --interconversion turns on the §3.2 / §7 mesh <-> RLS conversion; with either, the frame
// checked is the one exported (S, the regions' contours and their cavities).
//
//   stress [--runs N] [--first K] [--passes P] [--seed S] [--res R] [--write DIR] [--losses-reported-only]
//          [--no-particles] [--rls] [--interconversion]
// Run k has seed S * 1000003 + k; --first K starts at run K (to replay one run of a report).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "tracker/fluid/analytic_fields.hpp"
#include "tracker/mesh_overlap.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/surface_tracker.hpp"
#include "tracker/volume_ledger.hpp"

using namespace meniscus;
using namespace meniscus::tracker;

namespace {

constexpr double kLostFraction = 0.2;

struct Body {
  std::string shape;  // "sphere", "box" or "dumbbell" (two overlapping spheres of one material)
  Vec3 center, half;  // box: half extents; sphere and dumbbell: half.x() is the radius
  int material;       // 0-based liquid index
  bool rls = false;   // a sphere held by the RLS (--rls)
};

struct RunSpec {
  int materials = 3;
  std::vector<Body> bodies;
  int flow = 0;  // 0 curl noise, 1 Enright, 2 zones
  std::uint64_t seed = 1;
};

Aabb unit_box() {
  Aabb b;
  b.extend(Vec3::Zero());
  b.extend(Vec3::Ones());
  return b;
}

// Bodies placed one by one, apart from the others by at least 2h, or (one in three) touching
// one of them within a tenth of h.
RunSpec make_run(std::uint64_t seed, double h) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  RunSpec spec;
  spec.seed = seed;
  spec.materials = 3 + static_cast<int>(rng() % 7);
  spec.flow = static_cast<int>(rng() % 3);
  const int wanted = spec.materials + static_cast<int>(rng() % 4);
  std::vector<std::pair<Vec3, double>> placed;  // bounding spheres
  for (int tries = 0; tries < 2000 && static_cast<int>(spec.bodies.size()) < wanted; ++tries) {
    Body b;
    const double pick = u(rng);
    b.shape = pick < 0.5 ? "sphere" : pick < 0.8 ? "box" : "dumbbell";
    // Every body at least four cells across (2.5 h radius, boxes 2 h half-extents): thinner
    // ones are below what the 2h topology cells resolve, which the RLS conversion is for.
    const double r = h * (2.5 + 2.0 * u(rng));
    b.half = b.shape == "box" ? Vec3(r * (0.8 + 0.2 * u(rng)), r * (0.8 + 0.2 * u(rng)), r * (0.8 + 0.2 * u(rng)))
                              : Vec3(r, r, r);
    const double reach = b.shape == "dumbbell" ? 1.6 * r : b.half.norm();
    b.center = Vec3(0.2 + 0.6 * u(rng), 0.2 + 0.6 * u(rng), 0.2 + 0.6 * u(rng));
    const bool touch = !placed.empty() && u(rng) < 0.33 && b.shape == "sphere";
    if (touch) {
      const auto& [pc, pr] = placed[rng() % placed.size()];
      Vec3 dir(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      if (dir.norm() < 1e-6) continue;
      b.center = pc + dir.normalized() * (pr + reach + 0.1 * h);
    }
    if ((b.center.array() - reach < 0.1).any() || (b.center.array() + reach > 0.9).any()) continue;
    bool free = true;
    for (const auto& [pc, pr] : placed) free &= (pc - b.center).norm() >= pr + reach + (touch ? 0.05 * h : 2 * h);
    if (!free) continue;
    b.material = static_cast<int>(spec.bodies.size()) % spec.materials;
    placed.emplace_back(b.center, reach);
    spec.bodies.push_back(b);
  }
  return spec;
}

// With --rls, one sphere in three becomes an RLS region, drawn from a generator of its own so
// the bodies stay those of the run without it.
void make_some_rls(RunSpec& spec) {
  std::mt19937_64 rng(spec.seed ^ 0x9e3779b97f4a7c15ull);
  for (Body& b : spec.bodies) b.rls = b.shape == "sphere" && rng() % 3 == 0;
}

SurfaceMesh surfaces_of(const RunSpec& spec, double h) {
  SurfaceMesh s;
  for (const Body& b : spec.bodies) {
    if (b.rls) continue;
    const MaterialId m = kFirstLiquid + b.material;
    if (b.shape == "box") {
      s.append(make_box(b.center - b.half, b.center + b.half, h, m));
    } else if (b.shape == "sphere") {
      s.append(make_icosphere(b.center, b.half.x(), h, m));
    } else {
      const Vec3 off(0.6 * b.half.x(), 0, 0);
      s.append(make_icosphere(b.center - off, b.half.x(), h, m));
      s.append(make_icosphere(b.center + off, b.half.x(), h, m));
    }
  }
  return s;
}

// The RLS of the run's RLS spheres, or none.
std::optional<RegionalLevelSet> regions_of(const RunSpec& spec, double h) {
  std::vector<ImplicitRegion> shapes;
  RegionalLevelSet rls(unit_box(), h);
  for (const Body& b : spec.bodies) {
    if (!b.rls) continue;
    const Vec3 c = b.center;
    const double r = b.half.x();
    shapes.push_back({rls.add_region(kFirstLiquid + b.material), [c, r](const Vec3& x) { return (x - c).norm() - r; }});
  }
  if (shapes.empty()) return std::nullopt;
  rls.initialize(shapes);
  return rls;
}

std::vector<fluid::FlowZone> zones() {
  // The two halves pushed together for 1 s, then pulled apart.
  std::vector<fluid::FlowZone> z(4);
  for (int k = 0; k < 4; ++k) {
    const bool left = k % 2 == 0, pull = k >= 2;
    z[k].box.extend(Vec3(left ? 0.0 : 0.5, 0, 0));
    z[k].box.extend(Vec3(left ? 0.5 : 1.0, 1, 1));
    z[k].start = pull ? 1.0 : 0.0;
    z[k].end = pull ? 1e30 : 1.0;
    z[k].velocity = Vec3((left != pull ? 0.2 : -0.2), 0, 0);
  }
  return z;
}

std::unique_ptr<VelocityField> flow_of(const RunSpec& spec) {
  if (spec.flow == 1) return std::make_unique<fluid::EnrightField>(unit_box(), 2.0);
  if (spec.flow == 2) return std::make_unique<fluid::ZonesField>(zones());
  fluid::CurlNoiseOptions o;
  o.seed = spec.seed;
  o.amplitude = 0.3;
  return std::make_unique<fluid::CurlNoiseField>(unit_box(), o);
}

// The run as a scene file (tests/regressions/ format): `frames` frames of two substeps of dt.
// Writes the run as a scene file (the folder made if missing); false if it could not be written.
bool write_scene(const std::string& path, const RunSpec& spec, int res, double dt, int frames) {
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  std::ofstream f(path);
  f << "{\n \"name\": \"stress_" << spec.seed << "\",\n \"domain\": {\"min\": [0, 0, 0], \"max\": [1, 1, 1]},\n";
  f << " \"resolution\": " << res << ",\n \"materials\": [";
  for (int m = 0; m < spec.materials; ++m) f << (m ? ", " : "") << "{\"name\": \"liquid_" << m + 1 << "\"}";
  f << "],\n \"bodies\": [\n";
  for (size_t i = 0; i < spec.bodies.size(); ++i) {
    const Body& b = spec.bodies[i];
    const std::string mat = "\"material\": \"liquid_" + std::to_string(b.material + 1) + "\"";
    auto v3 = [](const Vec3& x) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g]", x.x(), x.y(), x.z());
      return std::string(buf);
    };
    char r[32];
    std::snprintf(r, sizeof r, "%.17g", b.half.x());
    if (b.shape == "box") {
      f << "  {\"shape\": \"box\", \"min\": " << v3(b.center - b.half) << ", \"max\": " << v3(b.center + b.half) << ", " << mat << "}";
    } else if (b.shape == "sphere") {
      f << "  {\"shape\": \"sphere\", \"center\": " << v3(b.center) << ", \"radius\": " << r << ", " << mat
        << (b.rls ? ", \"representation\": \"rls\"" : "") << "}";
    } else {
      const Vec3 off(0.6 * b.half.x(), 0, 0);
      f << "  {\"shape\": \"sphere\", \"center\": " << v3(b.center - off) << ", \"radius\": " << r << ", " << mat << "},\n";
      f << "  {\"shape\": \"sphere\", \"center\": " << v3(b.center + off) << ", \"radius\": " << r << ", " << mat << "}";
    }
    f << (i + 1 < spec.bodies.size() ? ",\n" : "\n");
  }
  f << " ],\n \"velocity\": ";
  if (spec.flow == 1) {
    f << "{\"type\": \"enright\", \"period\": 2}";
  } else if (spec.flow == 2) {
    f << "{\"type\": \"zones\", \"zones\": [{\"max\": [0.5, 1, 1], \"end\": 1, \"velocity\": [0.2, 0, 0]},"
         " {\"min\": [0.5, 0, 0], \"end\": 1, \"velocity\": [-0.2, 0, 0]},"
         " {\"max\": [0.5, 1, 1], \"start\": 1, \"velocity\": [-0.2, 0, 0]},"
         " {\"min\": [0.5, 0, 0], \"start\": 1, \"velocity\": [0.2, 0, 0]}]}";
  } else {
    f << "{\"type\": \"curl_noise\", \"seed\": " << spec.seed << ", \"amplitude\": 0.3}";
  }
  f << ",\n \"time\": {\"fps\": " << 1.0 / (2 * dt) << ", \"frames\": " << frames << ", \"substeps\": 2},\n";
  f << " \"output\": {\"preview\": false, \"meshes\": false}\n}\n";
  f.close();
  return static_cast<bool>(f);
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 100, first_run = 0, passes = 100, res = 32;
  std::uint64_t seed = 1;
  std::string write_dir;
  bool losses_fail = true, particles = true, with_rls = false, interconversion = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "stress: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--runs") runs = std::atoi(next().c_str());
    else if (a == "--first") first_run = std::atoi(next().c_str());
    else if (a == "--passes") passes = std::atoi(next().c_str());
    else if (a == "--seed") seed = std::strtoull(next().c_str(), nullptr, 10);
    else if (a == "--res") res = std::atoi(next().c_str());
    else if (a == "--write") write_dir = next();
    else if (a == "--losses-reported-only") losses_fail = false;
    else if (a == "--no-particles") particles = false;
    else if (a == "--rls") with_rls = true;
    else if (a == "--interconversion") interconversion = true;
    else {
      std::fprintf(stderr, "usage: stress [--runs N] [--first K] [--passes P] [--seed S] [--res R] [--write DIR] "
                   "[--losses-reported-only] [--no-particles] [--rls] [--interconversion]\n");
      return 2;
    }
  }
  if (runs < 1 || first_run < 0 || passes < 1 || res < 8) {
    std::fprintf(stderr, "stress: expected --runs >= 1, --first >= 0, --passes >= 1, --res >= 8\n");
    return 2;
  }
  const double h = 1.0 / res, dt = 0.6 * h;  // at most about h/2 of travel per substep at 0.3..0.8 speeds
  long total_passes = 0;
  int completed = 0, failed_runs = 0, loss_runs = 0;
  int open = 0, nonmanifold = 0, inside_out = 0, overlaps = 0, nans = 0, reverted = 0, losses = 0;
  int worst_overlap_nodes = 0;
  // Per flow: curl noise and Enright are divergence-free; the zones meet along a plane where
  // the flow converges, so bodies across it lose volume by construction.
  double worst_gain[3] = {0, 0, 0}, worst_loss[3] = {0, 0, 0};
  // Where the divergence-free flows' liquid went: each stage's change over all their runs, as a
  // fraction of their initial volume.
  StageVolumes by_stage;
  double divergence_free_volume = 0;
  bool written = false;
  for (int run = first_run; run < first_run + runs; ++run) {
    RunSpec spec = make_run(seed * 1000003ull + run, h);
    if (with_rls) make_some_rls(spec);
    TrackerOptions opt;
    opt.h = h;
    opt.particles.enabled = particles;  // off: debris is deleted and small pieces stay in S, as before particles
    opt.interconversion.enabled = interconversion;
    SurfaceTracker tracker(surfaces_of(spec, h), regions_of(spec, h), opt);
    const auto u = flow_of(spec);
    double t = 0;
    bool failed = false;
    std::string first, lost_first;
    int pass = 0, lost_pass = -1;
    // Volumes from after the first pass on: it merges each dumbbell's two overlapping spheres,
    // which the mesh volume counts twice before. A liquid's volume counts its particles.
    std::map<MaterialId, double> v0;
    for (; pass < passes && !failed; ++pass) {
      for (int s = 0; s < 2; ++s, t += dt) tracker.advance(*u, t, dt);
      const TopologyStats st = tracker.resolve_topology(u.get(), t);
      tracker.improve_and_convert();
      const auto stages = tracker.take_volume_changes();
      if (pass == 0) {
        v0 = tracker.liquid_volumes();
        if (spec.flow != 2) {
          for (const auto& [m, v] : v0) divergence_free_volume += v;
        }
      } else if (spec.flow != 2) {
        for (const auto& [m, sv] : stages) {
          by_stage += sv;
        }
      }
      ++total_passes;
      reverted += st.remesh.reverted;
      // With regions, the frame as exported: S with the regions' contours and cavities.
      const SurfaceMesh frame = with_rls || interconversion ? tracker.extract().as_mesh() : SurfaceMesh();
      const SurfaceMesh& checked = with_rls || interconversion ? frame : tracker.mesh();
      const MeshReport r = validate(checked);
      for (const MaterialReport& m : r.materials) {
        const bool o = m.boundary_edges > 0, nm = m.nonmanifold_edges + m.misoriented_edges + m.nonmanifold_vertices > 0;
        open += o;
        nonmanifold += nm;
        inside_out += m.volume < 0;
        failed |= o || nm || m.volume < 0;
      }
      bool nan = false;
      for (const Vec3& p : checked.positions()) nan |= !p.allFinite();
      nans += nan;
      const MeshOverlap ov = measure_overlap(checked, unit_box(), h, h / 10);
      worst_overlap_nodes = std::max(worst_overlap_nodes, ov.deep);
      overlaps += ov.deep > 0;
      failed |= nan || ov.deep > 0 || r.mixed_triangles > 0;
      // In the divergence-free flows a valid mesh that has lost liquid is a failure too.
      std::string lost;
      if (spec.flow != 2) {
        const auto now = tracker.liquid_volumes();
        for (const auto& [m, v] : v0) {
          const auto it = now.find(m);
          if ((it == now.end() ? 0.0 : it->second) < (1 - kLostFraction) * v) lost = "liquid_" + std::to_string(m - kFirstLiquid + 1);
        }
      }
      if (!lost.empty() && lost_pass < 0) {
        lost_pass = pass;
        lost_first = lost + " lost more than 20% of its volume";
      }
      if (failed) {
        first = !r.ok() ? r.first_defect() : nan ? "a vertex is not finite" : "overlap deeper than h/10";
      }
    }
    losses += lost_pass >= 0;
    const auto v1 = tracker.liquid_volumes();
    for (const auto& [m, v] : v0) {
      const auto it = v1.find(m);
      const double change = ((it == v1.end() ? 0.0 : it->second) - v) / v;
      if (change < -0.05 && spec.flow != 2) {
        std::printf("run %d (seed %llu, flow %d): liquid_%d changed by %+.1f%%\n", run,
                    static_cast<unsigned long long>(spec.seed), spec.flow, m - kFirstLiquid + 1, 100 * change);
      }
      worst_gain[spec.flow] = std::max(worst_gain[spec.flow], change);
      worst_loss[spec.flow] = std::min(worst_loss[spec.flow], change);
    }
    ++completed;
    if (lost_pass >= 0 && !failed) {
      std::printf("run %d (seed %llu, %d liquids, flow %d) lost liquid at pass %d: %s\n", run,
                  static_cast<unsigned long long>(spec.seed), spec.materials, spec.flow, lost_pass, lost_first.c_str());
    }
    if (failed) {
      std::printf("run %d (seed %llu, %d liquids, flow %d) failed at pass %d: %s\n", run,
                  static_cast<unsigned long long>(spec.seed), spec.materials, spec.flow, pass, first.c_str());
    }
    failed_runs += failed;
    loss_runs += lost_pass >= 0 && !failed;
    if ((failed || (losses_fail && lost_pass >= 0)) && !written && !write_dir.empty()) {
      const std::string path = write_dir + "/stress_" + std::to_string(spec.seed) + ".json";
      if (write_scene(path, spec, res, dt, failed ? pass : lost_pass + 1)) {
        std::printf("  written: %s\n", path.c_str());
        written = true;
      } else {
        std::printf("  could not write %s\n", path.c_str());
      }
    }
    std::fflush(stdout);
  }
  std::printf("runs completed %d/%d, passes %ld, runs ended by a defect %d, runs that lost liquid %d\n", completed, runs,
              total_passes, failed_runs, loss_runs);
  std::printf("defects: open %d, non-manifold %d, inside-out %d, overlap deeper than h/10 %d, NaN %d, "
              "liquid lost (over 20%%, curl noise and Enright) %d (reverted remeshes %d)\n", open, nonmanifold, inside_out,
              overlaps, nans, losses, reverted);
  std::printf("worst deep-overlap nodes %d\n", worst_overlap_nodes);
  const char* names[3] = {"curl noise", "Enright", "zones (converging by construction)"};
  for (int f = 0; f < 3; ++f) {
    std::printf("per-material volume change, %s: %+.3f%% to %+.3f%%\n", names[f], 100 * worst_loss[f], 100 * worst_gain[f]);
  }
  if (divergence_free_volume > 0) {
    const double v = divergence_free_volume;
    std::printf("curl noise and Enright, volume change by stage after the first pass: advection %+.2f%%, topology "
                "%+.2f%%, quality %+.2f%%, cleanup %+.2f%%\n",
                100 * by_stage.advection / v, 100 * by_stage.topology / v, 100 * by_stage.quality / v,
                100 * by_stage.cleanup / v);
  }
  return failed_runs > 0 || (losses_fail && loss_runs > 0) ? 1 : 0;
}
