// Assembly of the 7-point system over core cells in (z, y, x) order, the solve, and the
// pressure-gradient update of the faces.
#include "tracker/fluid/pressure_projection.hpp"

#include "base/union_find.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "base/check.hpp"
#include "base/stopwatch.hpp"

namespace meniscus::fluid {
namespace {

struct Context {
  const MacVelocity& vel;
  const ProjectionInput& in;
  const CellGrid& g;
  double rho(int cell) const { return (*in.density)[in.materials->material[cell]]; }
  bool core(int i, int j, int k) const {
    const BlockLayout& L = vel.layout;
    return (*in.core)[L.block_index(i >> BlockLayout::kShift, j >> BlockLayout::kShift, k >> BlockLayout::kShift)];
  }
  bool inside(int i, int j, int k) const { return g.inside({i, j, k}); }
  double open(int a, int i, int j, int k) const { return in.solids->open(a, i, j, k); }
  // A cell is solved for if it is core and some face of it is open.
  bool solved(int i, int j, int k) const {
    if (!inside(i, j, k) || !core(i, j, k)) return false;
    return open(0, i, j, k) > 0 || open(0, i + 1, j, k) > 0 || open(1, i, j, k) > 0 || open(1, i, j + 1, k) > 0 ||
           open(2, i, j, k) > 0 || open(2, i, j, k + 1) > 0;
  }
  // Density on the low-a face of cell (i, j, k), between it and its -a neighbour.
  double face_density(int a, int i, int j, int k) const {
    Ijk up{i, j, k}, down{i, j, k};
    --down[a];
    const bool in_up = inside(up[0], up[1], up[2]), in_down = inside(down[0], down[1], down[2]);
    if (!in_down) return rho(g.index(up[0], up[1], up[2]));
    if (!in_up) return rho(g.index(down[0], down[1], down[2]));
    const int cu = g.index(up[0], up[1], up[2]), cd = g.index(down[0], down[1], down[2]);
    const float theta = in.materials->crossing[a][cd];
    if (theta < 0) return rho(cd);
    return theta * rho(cd) + (1.0 - theta) * rho(cu);
  }
  // Hydrostatic pressure of still air at x (relative to the domain's first cell centre).
  double air_pressure(const Vec3& x) const {
    return (*in.density)[tracker::kAir] * in.gravity.dot(x - g.first_center);
  }
  double flux_divergence(int i, int j, int k) const {
    double d = 0;
    for (int a = 0; a < 3; ++a) {
      Ijk up{i, j, k};
      ++up[a];
      const long o_lo = vel.layout.offset(i, j, k), o_hi = vel.layout.offset(up[0], up[1], up[2]);
      const double u_lo = o_lo < 0 ? 0.0 : vel.u[a][o_lo], u_hi = o_hi < 0 ? 0.0 : vel.u[a][o_hi];
      d += open(a, up[0], up[1], up[2]) * u_hi - open(a, i, j, k) * u_lo;
    }
    return d;
  }
};

// The solved cells numbered in (z, y, x) order, grouped in lines along x for the
// preconditioner's wavefronts.
struct Unknowns {
  std::vector<int> index;     // per stored cell: its unknown, or -1
  std::vector<long> cell_of;  // per unknown: its stored cell
  std::vector<int> line_start;
  std::vector<std::array<int, 2>> line_jk;
  int count() const { return static_cast<int>(cell_of.size()); }
  int at(const Context& cx, const Ijk& c) const {
    const long o = cx.inside(c[0], c[1], c[2]) ? cx.vel.layout.offset(c[0], c[1], c[2]) : -1;
    return o >= 0 ? index[o] : -1;
  }
};

Unknowns number_unknowns(const Context& cx) {
  const BlockLayout& L = cx.vel.layout;
  Unknowns u;
  u.index.assign(L.value_count(), -1);
  for (int k = 0; k < cx.g.n[2]; ++k) {
    for (int j = 0; j < cx.g.n[1]; ++j) {
      const size_t first = u.cell_of.size();
      for (int i = 0; i < cx.g.n[0]; ++i) {
        if (!cx.solved(i, j, k)) continue;
        const long o = L.offset(i, j, k);
        MENISCUS_CHECK(o >= 0, "core cell without storage");
        u.index[o] = u.count();
        u.cell_of.push_back(o);
      }
      if (u.cell_of.size() > first) u.line_start.push_back(static_cast<int>(first)), u.line_jk.push_back({j, k});
    }
  }
  u.line_start.push_back(u.count());
  return u;
}

// Row r of the 7-point system: face weights A_f / rho_f, neighbours that are unknowns coupled,
// the others (air, outside the core) as Dirichlet values of still air's pressure.
void assemble_row(const Context& cx, const Unknowns& u, int r, double scale, PoissonSystem& A, std::vector<double>& b,
                  std::vector<std::uint8_t>& dirichlet) {
  const Ijk c = cx.vel.layout.point(u.cell_of[r]);
  double target = 0;  // the flux the cell should keep: its target divergence times dx
  if (cx.in.target_divergence) {
    const int m = cx.in.materials->material[cx.g.index(c[0], c[1], c[2])];
    if (m >= 0 && m < static_cast<int>(cx.in.target_divergence->size())) target = (*cx.in.target_divergence)[m] * cx.g.dx;
  }
  b[r] = -(cx.flux_divergence(c[0], c[1], c[2]) - target) * scale;
  for (int a = 0; a < 3; ++a) {
    for (int side = 0; side < 2; ++side) {
      Ijk face = c, nb = c;
      if (side == 0) {
        --nb[a];
      } else {
        ++face[a];
        ++nb[a];
      }
      const double A_f = cx.open(a, face[0], face[1], face[2]);
      if (A_f <= 0) continue;
      const double w = A_f / cx.face_density(a, face[0], face[1], face[2]);
      A.diag[r] += w;
      const int q = u.at(cx, nb);
      if (q >= 0) {
        (side == 0 ? A.lo : A.hi)[a][r] = q;
        (side == 0 ? A.w_lo : A.w_hi)[a][r] = w;
      } else {
        b[r] += w * cx.air_pressure(cx.g.center(nb[0], nb[1], nb[2]));
        dirichlet[r] = 1;
      }
    }
  }
}

// A region of incompressible phases closed on all sides (the inside of a sealed container,
// a closed domain) has p defined up to a constant, and its compatibility condition
// sum(b) = 0 holds only to round-off: remove the mean of b over each such region. Regions
// are the connected components of the couplings, numbered in index order.
void remove_closed_region_means(const PoissonSystem& A, const std::vector<std::uint8_t>& dirichlet,
                                std::vector<double>& b) {
  const int n = static_cast<int>(b.size());
  UnionFind sets(n);
  for (int r = 0; r < n; ++r) {
    for (int a = 0; a < 3; ++a) {
      if (A.lo[a][r] >= 0) sets.unite(r, A.lo[a][r]);
    }
  }
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  std::vector<std::uint8_t> open_region(n, 0);
  for (int r = 0; r < n; ++r) {
    const int c = sets.find(r);
    sum[c] += b[r];
    ++count[c];
    if (dirichlet[r]) open_region[c] = 1;
  }
  for (int r = 0; r < n; ++r) {
    const int c = sets.find(r);
    if (!open_region[c]) b[r] -= sum[c] / count[c];
  }
}

// Gradient update of every stored face next to a solved cell; closed faces get zero.
void apply_pressure_gradient(const Context& cx, const Unknowns& u, const std::vector<double>& x, double dt,
                             MacVelocity& vel, std::array<std::vector<std::uint8_t>, 3>* valid) {
  const BlockLayout& L = vel.layout;
  if (valid) {
    for (int a = 0; a < 3; ++a) valid->at(a).assign(L.value_count(), 0);
  }
  tbb::parallel_for(0, L.stored_count(), [&](int s) {
    for (long o = long(s) * BlockLayout::kCells; o < long(s + 1) * BlockLayout::kCells; ++o) {
      const Ijk p = L.point(o);
      for (int a = 0; a < 3; ++a) {
        const double A_f = cx.open(a, p[0], p[1], p[2]);
        if (A_f <= 0) {
          vel.u[a][o] = 0.0;
          continue;
        }
        Ijk down = p;
        --down[a];
        auto value = [&](const Ijk& c, bool& solved) {
          const int q = u.at(cx, c);
          solved = q >= 0;
          return solved ? x[q] : cx.air_pressure(cx.g.center(c[0], c[1], c[2]));
        };
        bool s_up, s_down;
        const double pu = value(p, s_up), pd = value(down, s_down);
        if (!s_up && !s_down) continue;
        vel.u[a][o] -= dt / (cx.face_density(a, p[0], p[1], p[2]) * cx.g.dx) * (pu - pd);
        if (valid) (*valid)[a][o] = 1;
      }
    }
  });
}

}  // namespace

double max_divergence(const MacVelocity& vel, const ProjectionInput& in) {
  const CellGrid& g = vel.layout.grid();
  const Context cx{vel, in, g};
  std::vector<double> per_k(g.n[2], 0.0);
  tbb::parallel_for(0, g.n[2], [&](int k) {
    for (int j = 0; j < g.n[1]; ++j) {
      for (int i = 0; i < g.n[0]; ++i) {
        if (cx.solved(i, j, k)) per_k[k] = std::max(per_k[k], std::abs(cx.flux_divergence(i, j, k)) / g.dx);
      }
    }
  });
  return per_k.empty() ? 0.0 : *std::max_element(per_k.begin(), per_k.end());
}

ProjectionStats project(MacVelocity& vel, std::vector<double>& pressure, const ProjectionInput& in, double dt,
                        const PcgOptions& options, std::array<std::vector<std::uint8_t>, 3>* valid) {
  MENISCUS_CHECK(in.materials && in.density && in.solids && in.core, "projection input incomplete");
  const BlockLayout& L = vel.layout;
  const Context cx{vel, in, L.grid()};
  ProjectionStats st;
  Stopwatch watch;
  st.divergence_before = max_divergence(vel, in);

  const Unknowns u = number_unknowns(cx);
  const int n = u.count();
  st.unknowns = n;
  PoissonSystem A;
  A.resize(n);
  A.set_lines(u.line_start, u.line_jk);
  std::vector<double> b(n, 0.0), x(n, 0.0);
  std::vector<std::uint8_t> dirichlet(n, 0);
  const double scale = cx.g.dx / dt;
  tbb::parallel_for(0, n, [&](int r) {
    x[r] = pressure.empty() ? 0.0 : pressure[u.cell_of[r]];
    assemble_row(cx, u, r, scale, A, b, dirichlet);
  });
  remove_closed_region_means(A, dirichlet, b);
  st.seconds_build = watch.lap();
  st.solve = solve_pcg(A, b, x, options);
  st.seconds_solve = watch.lap();

  if (pressure.size() != L.value_count()) pressure.assign(L.value_count(), 0.0);
  for (int r = 0; r < n; ++r) pressure[u.cell_of[r]] = x[r];
  apply_pressure_gradient(cx, u, x, dt, vel, valid);
  st.divergence_after = max_divergence(vel, in);
  st.seconds_update = watch.lap();
  return st;
}

}  // namespace meniscus::fluid
