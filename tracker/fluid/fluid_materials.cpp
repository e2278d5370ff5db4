// Gap filling along grid lines, then sliver cells, then the interface crossings next to every
// changed cell.
#include "tracker/fluid/fluid_materials.hpp"

#include <cstdint>

namespace meniscus::fluid {

using tracker::kAir;
using tracker::kFirstLiquid;
using tracker::MaterialId;

namespace {

// An interface crossing that gap or sliver filling left undecided (axis, lower and upper cell).
struct Pending {
  int a, cl, ch;
  tracker::Ijk lo;
};

void fill_gaps(const tracker::CellMaterials& in, const SolidFractions& solids, const FluidMaterialsOptions& options,
               FluidMaterials& out, std::vector<int>& changed) {
  const CellGrid& g = in.grid;
  const std::vector<MaterialId>& raw = in.material;
  std::vector<MaterialId>& mat = out.cells.material;
  const auto wall = [&](int i, int j, int k) { return solids.center_in_solid(i, j, k); };
  // Runs of air along each axis bounded by liquid at one end and liquid or wall (a solid
  // cell or the domain's side, not its open top) at the other.
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, w = (a + 2) % 3;
    for (int jw = 0; jw < g.n[w]; ++jw) {
      for (int ju = 0; ju < g.n[u]; ++ju) {
        const auto cell_at = [&](int t) {
          tracker::Ijk c;
          c[a] = t, c[u] = ju, c[w] = jw;
          return c;
        };
        // End kinds: 0 air-ish (open), 1 wall, 2 liquid m.
        const auto bound = [&](int t, MaterialId& m) {
          if (t < 0 || t >= g.n[a]) return (a == 1 && t >= g.n[a] && solids.open_top()) ? 0 : 1;
          const tracker::Ijk c = cell_at(t);
          if (wall(c[0], c[1], c[2])) return 1;
          m = raw[g.index(c[0], c[1], c[2])];
          return m >= kFirstLiquid ? 2 : 0;
        };
        for (int t = 0; t < g.n[a]; ++t) {
          tracker::Ijk c = cell_at(t);
          if (raw[g.index(c[0], c[1], c[2])] != kAir || wall(c[0], c[1], c[2])) continue;
          int e = t;
          while (e < g.n[a]) {
            const tracker::Ijk q = cell_at(e);
            if (raw[g.index(q[0], q[1], q[2])] != kAir || wall(q[0], q[1], q[2])) break;
            ++e;
          }
          MaterialId lo_m = -1, hi_m = -1;
          const int lo = bound(t - 1, lo_m), hi = bound(e, hi_m);
          // Liquid-liquid: any direction. Liquid-wall: sideways, or a film under the liquid (the
          // wall below it); not the air under an overhanging wall above a liquid's surface.
          const bool fills = lo == 2 && hi == 2 ? true : (lo == 2 && hi == 1) ? a != 1 : (lo == 1 && hi == 2);
          if (e - t <= options.max_gap_cells && fills) {
            const MaterialId fill = lo == 2 ? lo_m : hi_m;
            for (int q = t; q < e; ++q) {
              const tracker::Ijk cq = cell_at(q);
              const int cell = g.index(cq[0], cq[1], cq[2]);
              if (mat[cell] == kAir) mat[cell] = fill, changed.push_back(cell), ++out.gap_cells;
            }
          }
          t = e;
        }
      }
    }
  }
}

void fill_slivers(const tracker::CellMaterials& in, const SolidFractions& solids, FluidMaterials& out,
                  std::vector<int>& changed) {
  const CellGrid& g = in.grid;
  std::vector<MaterialId>& mat = out.cells.material;
  const auto wall = [&](int i, int j, int k) { return solids.center_in_solid(i, j, k); };
  // Sliver cells: the phase across the most open face to a cell outside the solids, or, for
  // cells deep in a wall, to a sliver cell already given one (a few layers, in a fixed order).
  if (solids.has_solids()) {
    std::vector<std::uint8_t> known(g.count(), 0);
    for (int k = 0; k < g.n[2]; ++k)
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i) known[g.index(i, j, k)] = !wall(i, j, k);
    for (int layer = 0; layer < 3; ++layer) {
      const std::vector<MaterialId> before = mat;
      const std::vector<std::uint8_t> known_before = known;
      for (int k = 0; k < g.n[2]; ++k) {
        for (int j = 0; j < g.n[1]; ++j) {
          for (int i = 0; i < g.n[0]; ++i) {
            const int cell = g.index(i, j, k);
            if (known_before[cell]) continue;
            double best = 0;
            MaterialId m = -1;
            const tracker::Ijk c{i, j, k};
            for (int a = 0; a < 3; ++a) {
              for (int s = 0; s < 2; ++s) {
                tracker::Ijk nb = c, face = c;
                if (s == 0) {
                  --nb[a];
                } else {
                  ++nb[a], ++face[a];
                }
                if (nb[a] < 0 || nb[a] >= g.n[a] || !known_before[g.index(nb[0], nb[1], nb[2])]) continue;
                const double open = solids.open(a, face[0], face[1], face[2]);
                if (open > best) best = open, m = before[g.index(nb[0], nb[1], nb[2])];
              }
            }
            if (m < 0) continue;
            known[cell] = 1;
            if (m != mat[cell]) mat[cell] = m, changed.push_back(cell), ++out.sliver_cells;
          }
        }
      }
    }
  }
}

// Each undecided crossing takes the average of the neighbouring lines' crossings of the same
// ordered pair of phases, a few rounds, so that it reaches through the filled cells.
void continue_crossings(const tracker::CellMaterials& in, const FluidMaterialsOptions& options, FluidMaterials& out,
                        std::vector<Pending> pending, std::vector<std::uint8_t> (&known_crossing)[3]) {
  const CellGrid& g = in.grid;
  const std::vector<MaterialId>& mat = out.cells.material;
  for (int round = 0; round < options.max_gap_cells + 4 && !pending.empty(); ++round) {
    std::vector<std::pair<int, float>> found;  // (index into pending, crossing)
    std::vector<Pending> still;
    for (const Pending& q : pending) {
      if (known_crossing[q.a][q.cl]) continue;  // the same pair seen from both of its cells
      double sum = 0;
      int count = 0;
      for (int d = 0; d < 3; ++d) {
        if (d == q.a) continue;
        for (int s = -1; s <= 1; s += 2) {
          tracker::Ijk lo = q.lo, hi = q.lo;
          lo[d] += s, hi[d] += s, ++hi[q.a];
          if (lo[d] < 0 || lo[d] >= g.n[d]) continue;
          const int nl = g.index(lo[0], lo[1], lo[2]), nh = g.index(hi[0], hi[1], hi[2]);
          if (!known_crossing[q.a][nl] || mat[nl] != mat[q.cl] || mat[nh] != mat[q.ch]) continue;
          sum += out.cells.crossing[q.a][nl];
          ++count;
        }
      }
      if (count) {
        found.push_back({int(still.size()), float(sum / count)});
      }
      still.push_back(q);
    }
    if (found.empty()) break;
    std::vector<std::uint8_t> done(still.size(), 0);
    for (const auto& [i, t] : found) {
      out.cells.crossing[still[i].a][still[i].cl] = t;
      known_crossing[still[i].a][still[i].cl] = 1;
      done[i] = 1;
    }
    pending.clear();
    for (size_t i = 0; i < still.size(); ++i) {
      if (!done[i]) pending.push_back(still[i]);
    }
  }
}

void set_crossings(const tracker::CellMaterials& in, const FluidMaterialsOptions& options, FluidMaterials& out,
                   const std::vector<int>& changed) {
  const CellGrid& g = in.grid;
  const std::vector<MaterialId>& raw = in.material;
  const std::vector<MaterialId>& mat = out.cells.material;
  // Interfaces next to a changed cell: none where the materials now agree. Where they differ
  // and the mesh gave none, the filled cells continue their neighbours' phases, so the
  // interface continues the neighbouring lines' crossing of the same pair of phases (a gap
  // column's free surface at the height of the liquid's beside it): a crossing at mid-cell
  // instead would tilt the density faces against gravity, and the projection cannot balance
  // such a density field at rest. Lines with no such neighbour, even after the others have
  // taken theirs, keep mid-cell.
  std::vector<Pending> pending;
  std::vector<std::uint8_t> known_crossing[3];
  for (int a = 0; a < 3; ++a) {
    known_crossing[a].assign(g.count(), 0);
  }
  for (int a = 0; a < 3; ++a) {
    for (int cell = 0; cell < g.count(); ++cell) {
      known_crossing[a][cell] = out.cells.crossing[a][cell] >= 0;
    }
  }
  for (const int cell : changed) {
    const tracker::Ijk c{cell % g.n[0], (cell / g.n[0]) % g.n[1], cell / (g.n[0] * g.n[1])};
    for (int a = 0; a < 3; ++a) {
      for (int s = 0; s < 2; ++s) {
        tracker::Ijk lo = c;
        if (s == 0) --lo[a];
        if (lo[a] < 0 || lo[a] + 1 >= g.n[a]) continue;
        tracker::Ijk hi = lo;
        ++hi[a];
        const int cl = g.index(lo[0], lo[1], lo[2]), ch = g.index(hi[0], hi[1], hi[2]);
        const bool was_interface = raw[cl] != raw[ch] && in.crossing[a][cl] >= 0;
        if (mat[cl] == mat[ch]) {
          out.cells.crossing[a][cl] = -1.0f;
          known_crossing[a][cl] = 0;
        } else if (!was_interface) {
          out.cells.crossing[a][cl] = 0.5f;
          known_crossing[a][cl] = 0;
          pending.push_back({a, cl, ch, lo});
        }
      }
    }
  }
  continue_crossings(in, options, out, std::move(pending), known_crossing);
}

}  // namespace

FluidMaterials fluid_materials(const tracker::CellMaterials& in, const SolidFractions& solids,
                               const FluidMaterialsOptions& options) {
  FluidMaterials out{in, 0, 0};
  std::vector<int> changed;
  fill_gaps(in, solids, options, out, changed);
  fill_slivers(in, solids, out, changed);
  set_crossings(in, options, out, changed);
  return out;
}


}  // namespace meniscus::fluid
