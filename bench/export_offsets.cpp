// The interface offsets of the mesh exports on a real run (issue 15): every frame, the contacts
// moved by "overlap" and by "gap" (output.export.offset), and measured: how far apart the two
// copies of each contact end up against the requested distance, how many vertices the
// quarter-edge limit and the fold guard held back, how many the crossing guard put back, and how
// many crossing triangle pairs the offsets still added to a mesh (a self-intersection).
//
//   build/bench/export_offsets [SCENE] [--frames N] [--offset F]   (F in h; default the scene's)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <unordered_map>

#include "pipeline/export_interfaces.hpp"
#include "pipeline/export_mesh.hpp"
#include "pipeline/initial_surfaces.hpp"
#include "pipeline/scene_parse.hpp"
#include "pipeline/simulation.hpp"
#include "tracker/triangle_grid.hpp"

using namespace meniscus;
using namespace meniscus::pipeline;

namespace {

struct Worst {
  long contact_vertices = 0, limited = 0, new_crossings = 0;
  double worst_error_h = 0;  // max | copy distance - requested | / h
  long wall_vertices = 0, wall_limited = 0;
  double worst_wall_error_h = 0;  // max | distance to the wall - requested | / h over the moved vertices
  long wall_off = 0;              // moved vertices more than 0.1 h off (the fold guard shortened their move)
  long undone = 0;                // vertices the crossing guard put back
};

void measure(std::vector<ExportMesh> meshes, const std::vector<ExportMesh>& solids, double distance, double h, Worst& w) {
  const auto before = meshes;
  const auto nb = contact_neighbours(meshes);
  // The contacts' copies measured after their own move, the walls after everything.
  auto contacts_moved = meshes;
  offset_contacts(contacts_moved, distance);
  const auto touching = solid_neighbours(contacts_moved, solids, 0.5 * h);
  const OffsetReport r = apply_offsets(meshes, solids, distance, 0.5 * h, h);
  w.contact_vertices += r.contacts.contact_vertices;
  w.limited += r.contacts.limited_vertices;
  w.wall_vertices += r.walls.contact_vertices;
  w.wall_limited += r.walls.limited_vertices;
  w.undone += r.undone;
  std::vector<tracker::TriangleGrid> walls;
  for (const auto& s : solids) walls.emplace_back(s.positions, s.triangles, 2 * h);
  for (size_t i = 0; i < meshes.size(); ++i) {
    for (size_t v = 0; v < meshes[i].positions.size(); ++v) {
      const int s = touching[i][v];
      if (s < 0) continue;
      if (meshes[i].positions[v] == contacts_moved[i].positions[v]) continue;  // not moved
      const double e = std::abs(walls[s].distance(meshes[i].positions[v], 4 * h) - std::abs(distance)) / h;
      w.worst_wall_error_h = std::max(w.worst_wall_error_h, e);
      w.wall_off += e > 0.1;
    }
  }
  for (size_t i = 0; i < meshes.size(); ++i) {
    std::vector<bool> moved(meshes[i].positions.size(), false);
    for (size_t v = 0; v < moved.size(); ++v) moved[v] = meshes[i].positions[v] != before[i].positions[v];
    // The tracked meshes may cross themselves slightly already (§6.1 allows it between passes).
    w.new_crossings += std::max(0L, count_crossings(meshes[i], moved, h) - count_crossings(before[i], moved, h));
    // Distance from each moved contact vertex to the neighbour's contact copy (its triangles facing
    // i), before the walls' moves.
    const auto& c = contacts_moved;
    for (size_t j = 0; j < c.size(); ++j) {
      if (i == j) continue;
      std::vector<std::array<int, 3>> tris;
      for (size_t t = 0; t < c[j].triangles.size(); ++t) {
        if (nb[j][t] == static_cast<int>(i)) tris.push_back(c[j].triangles[t]);
      }
      if (tris.empty()) continue;
      const tracker::TriangleGrid grid(c[j].positions, tris, 2 * h);
      for (size_t t = 0; t < c[i].triangles.size(); ++t) {
        if (nb[i][t] != static_cast<int>(j)) continue;
        for (int v : c[i].triangles[t]) {
          const double d = grid.distance(c[i].positions[v], 4 * h);
          w.worst_error_h = std::max(w.worst_error_h, std::abs(d - std::abs(distance)) / h);
        }
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string file = "scenes/merge_split.json";
  int frames = -1;
  double offset = -1;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--offset") && i + 1 < argc) offset = std::atof(argv[++i]);
    else file = argv[i];
  }
  const SceneDesc scene = load_scene(file);
  const double h = scene.h();
  const double d = (offset > 0 ? offset : scene.output.exports.offset) * h;
  if (frames < 0) frames = scene.time.frames;
  InitialSurfaces initial = build_initial_surfaces(scene);
  std::vector<SolidMesh> solid_bodies = initial.solids;
  const std::vector<ExportMesh> solids = export_solids(scene, solid_bodies);
  Simulation sim(scene, std::move(initial));
  Worst overlap, gap;
  for (int f = 0; f < frames; ++f) {
    if (f > 0) sim.step();
    const Frame fr = sim.frame();
    const auto meshes = export_liquids(scene, fr.surfaces, nullptr, fr.time);
    measure(meshes, solids, d, h, overlap);
    measure(meshes, solids, -d, h, gap);
  }
  std::printf("%s, %d frames, copies %.3g h apart\n", file.c_str(), frames, d / h);
  for (const auto& [name, w] : {std::pair<const char*, const Worst&>{"overlap", overlap}, {"gap", gap}}) {
    std::printf("  %-8s liquid contacts: vertices %ld (summed over frames), limited %ld, worst |distance - requested| %.4f h\n"
                "           walls: vertices %ld, limited by the fold guard %ld, worst |distance - requested| %.4f h, %ld off by > 0.1 h\n"
                "           crossing triangle pairs added %ld (after %ld vertices put back)\n",
                name, w.contact_vertices, w.limited, w.worst_error_h, w.wall_vertices, w.wall_limited,
                w.worst_wall_error_h, w.wall_off, w.new_crossings, w.undone);
  }
  return 0;
}
