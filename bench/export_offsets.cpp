// The interface offsets of the mesh exports on a real run (issue 15): every frame, the contacts
// moved by "overlap" and by "gap" (output.export.offset), and measured: how far apart the two
// copies of each contact end up against the requested distance, how many vertices the
// quarter-edge limit held back, and how many edge-triangle crossings the move added to a mesh
// (a self-intersection the offset made).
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

bool segment_crosses(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  if (dp * dq >= 0) return false;
  const Vec3 x = p + (q - p) * (dp / (dp - dq));
  const double s1 = n.dot((b - a).cross(x - a)), s2 = n.dot((c - b).cross(x - b)), s3 = n.dot((a - c).cross(x - c));
  return (s1 > 0 && s2 > 0 && s3 > 0) || (s1 < 0 && s2 < 0 && s3 < 0);
}

// Crossings of the edges at the `moved` vertices with triangles sharing no vertex with them,
// found through bins of edge `cell`.
long crossings_near(const ExportMesh& m, const std::vector<bool>& moved, double cell) {
  auto bin = [cell](const Vec3& p) {
    return std::array<long, 3>{std::lround(std::floor(p.x() / cell)), std::lround(std::floor(p.y() / cell)),
                               std::lround(std::floor(p.z() / cell))};
  };
  std::map<std::array<long, 3>, std::vector<int>> bins;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    Vec3 lo = m.positions[m.triangles[t][0]], hi = lo;
    for (int v : m.triangles[t]) lo = lo.cwiseMin(m.positions[v]), hi = hi.cwiseMax(m.positions[v]);
    const auto a = bin(lo), b = bin(hi);
    for (long x = a[0]; x <= b[0]; ++x)
      for (long y = a[1]; y <= b[1]; ++y)
        for (long z = a[2]; z <= b[2]; ++z) bins[{x, y, z}].push_back(static_cast<int>(t));
  }
  long crossings = 0;
  for (const auto& e : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int p = e[k], q = e[(k + 1) % 3];
      if (p > q || !(moved[p] || moved[q])) continue;  // each edge once (closed meshes: both orientations)
      const Vec3 lo = m.positions[p].cwiseMin(m.positions[q]), hi = m.positions[p].cwiseMax(m.positions[q]);
      const auto a = bin(lo), b = bin(hi);
      std::vector<int> seen;
      for (long x = a[0]; x <= b[0]; ++x)
        for (long y = a[1]; y <= b[1]; ++y)
          for (long z = a[2]; z <= b[2]; ++z) {
            const auto it = bins.find({x, y, z});
            if (it != bins.end()) seen.insert(seen.end(), it->second.begin(), it->second.end());
          }
      std::sort(seen.begin(), seen.end());
      seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
      for (int t : seen) {
        const auto& tri = m.triangles[t];
        if (std::count(tri.begin(), tri.end(), p) || std::count(tri.begin(), tri.end(), q)) continue;
        crossings += segment_crosses(m.positions[p], m.positions[q], m.positions[tri[0]], m.positions[tri[1]], m.positions[tri[2]]);
      }
    }
  }
  return crossings;
}

struct Worst {
  long contact_vertices = 0, limited = 0, new_crossings = 0;
  double worst_error_h = 0;  // max | copy distance - requested | / h
};

void measure(std::vector<ExportMesh> meshes, double distance, double h, Worst& w) {
  const auto before = meshes;
  const auto nb = contact_neighbours(meshes);
  const OffsetStats st = offset_contacts(meshes, distance);
  w.contact_vertices += st.contact_vertices;
  w.limited += st.limited_vertices;
  for (size_t i = 0; i < meshes.size(); ++i) {
    std::vector<bool> moved(meshes[i].positions.size(), false);
    for (size_t v = 0; v < moved.size(); ++v) moved[v] = meshes[i].positions[v] != before[i].positions[v];
    w.new_crossings += crossings_near(meshes[i], moved, 2 * h) - crossings_near(before[i], moved, 2 * h);
    // Distance from each moved contact vertex to the neighbour's contact copy (its triangles facing i).
    for (size_t j = 0; j < meshes.size(); ++j) {
      if (i == j) continue;
      std::vector<std::array<int, 3>> tris;
      for (size_t t = 0; t < meshes[j].triangles.size(); ++t) {
        if (nb[j][t] == static_cast<int>(i)) tris.push_back(meshes[j].triangles[t]);
      }
      if (tris.empty()) continue;
      const tracker::TriangleGrid grid(meshes[j].positions, tris, 2 * h);
      for (size_t t = 0; t < meshes[i].triangles.size(); ++t) {
        if (nb[i][t] != static_cast<int>(j)) continue;
        for (int v : meshes[i].triangles[t]) {
          const double d = grid.distance(meshes[i].positions[v], 4 * h);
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
  Simulation sim(scene, build_initial_surfaces(scene));
  Worst overlap, gap;
  for (int f = 0; f < frames; ++f) {
    if (f > 0) sim.step();
    const Frame fr = sim.frame();
    const auto meshes = export_liquids(scene, fr.surfaces, nullptr, fr.time);
    measure(meshes, d, h, overlap);
    measure(meshes, -d, h, gap);
  }
  std::printf("%s, %d frames, copies %.3g h apart\n", file.c_str(), frames, d / h);
  for (const auto& [name, w] : {std::pair<const char*, const Worst&>{"overlap", overlap}, {"gap", gap}}) {
    std::printf("  %-8s contact vertices %ld (summed over frames), limited %ld, worst |distance - requested| %.4f h, "
                "crossings added %ld\n", name, w.contact_vertices, w.limited, w.worst_error_h, w.new_crossings);
  }
  return 0;
}
