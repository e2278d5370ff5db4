// MIC(0)-PCG with slab-parallel triangular solves and deterministic reductions.
#include "tracker/fluid/mic_pcg.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace meniscus::fluid {

void PoissonSystem::resize(int n) {
  diag.assign(n, 0.0);
  for (int a = 0; a < 3; ++a) {
    lo[a].assign(n, -1);
    hi[a].assign(n, -1);
    w_lo[a].assign(n, 0.0);
    w_hi[a].assign(n, 0.0);
  }
}

namespace {

int slab_count(const PoissonSystem& A) { return static_cast<int>(A.slab_start.size()) - 1; }

template <class F>
void for_slabs(const PoissonSystem& A, F&& f) {
  tbb::parallel_for(0, slab_count(A), [&](int s) { f(A.slab_start[s], A.slab_start[s + 1]); });
}

// Sum over slabs of per-slab partial sums, each in index order: independent of the threads.
template <class F>
double reduce(const PoissonSystem& A, F&& term) {
  std::vector<double> part(slab_count(A), 0.0);
  tbb::parallel_for(0, slab_count(A), [&](int s) {
    double sum = 0;
    for (int i = A.slab_start[s]; i < A.slab_start[s + 1]; ++i) sum += term(i);
    part[s] = sum;
  });
  double total = 0;
  for (double p : part) total += p;
  return total;
}

double max_abs(const PoissonSystem& A, const std::vector<double>& v) {
  std::vector<double> part(slab_count(A), 0.0);
  tbb::parallel_for(0, slab_count(A), [&](int s) {
    double m = 0;
    for (int i = A.slab_start[s]; i < A.slab_start[s + 1]; ++i) m = std::max(m, std::abs(v[i]));
    part[s] = m;
  });
  return part.empty() ? 0.0 : *std::max_element(part.begin(), part.end());
}

void multiply(const PoissonSystem& A, const std::vector<double>& x, std::vector<double>& y) {
  for_slabs(A, [&](int b, int e) {
    for (int i = b; i < e; ++i) {
      double v = A.diag[i] * x[i];
      for (int a = 0; a < 3; ++a) {
        if (A.lo[a][i] >= 0) v -= A.w_lo[a][i] * x[A.lo[a][i]];
        if (A.hi[a][i] >= 0) v -= A.w_hi[a][i] * x[A.hi[a][i]];
      }
      y[i] = v;
    }
  });
}

// Inverse pivots of MIC(0), per slab; couplings that leave the slab are dropped.
std::vector<double> factor(const PoissonSystem& A, const PcgOptions& o) {
  std::vector<double> p(A.size(), 0.0);
  for_slabs(A, [&](int b, int e) {
    for (int i = b; i < e; ++i) {
      double d = A.diag[i];
      for (int a = 0; a < 3; ++a) {
        const int l = A.lo[a][i];
        if (l < b) continue;
        const double wp = A.w_lo[a][i] * p[l];
        d -= wp * wp;
        double off = 0;
        for (int c = 0; c < 3; ++c) {
          if (c != a && A.hi[c][l] >= 0 && A.hi[c][l] < e) off += A.w_hi[c][l];
        }
        d -= o.tau * A.w_lo[a][i] * off * p[l] * p[l];
      }
      if (d < o.sigma * A.diag[i]) d = A.diag[i];
      p[i] = d > 0 ? 1.0 / std::sqrt(d) : 0.0;
    }
  });
  return p;
}

void apply_preconditioner(const PoissonSystem& A, const std::vector<double>& p, const std::vector<double>& r,
                          std::vector<double>& q, std::vector<double>& z) {
  for_slabs(A, [&](int b, int e) {
    for (int i = b; i < e; ++i) {
      double t = r[i];
      for (int a = 0; a < 3; ++a) {
        const int l = A.lo[a][i];
        if (l >= b) t += A.w_lo[a][i] * p[l] * q[l];
      }
      q[i] = t * p[i];
    }
    for (int i = e - 1; i >= b; --i) {
      double t = q[i];
      for (int a = 0; a < 3; ++a) {
        const int h = A.hi[a][i];
        if (h >= 0 && h < e) t += A.w_hi[a][i] * p[i] * z[h];
      }
      z[i] = t * p[i];
    }
  });
}

}  // namespace

PcgResult solve_pcg(const PoissonSystem& A, const std::vector<double>& b, std::vector<double>& x,
                    const PcgOptions& o) {
  const int n = A.size();
  PcgResult res;
  if (static_cast<int>(x.size()) != n) x.assign(n, 0.0);
  if (n == 0) {
    res.converged = true;
    return res;
  }
  const double bnorm = max_abs(A, b);
  std::vector<double> r(n), z(n), q(n), s(n), t(n);
  multiply(A, x, t);
  for_slabs(A, [&](int lo, int hi) {
    for (int i = lo; i < hi; ++i) r[i] = b[i] - t[i];
  });
  const double target = o.tolerance * bnorm;
  double rnorm = max_abs(A, r);
  res.relative_residual = bnorm > 0 ? rnorm / bnorm : 0.0;
  if (rnorm <= target) {
    res.converged = true;
    return res;
  }
  std::vector<double> pivots;
  if (o.precondition) pivots = factor(A, o);
  auto precondition = [&]() {
    if (o.precondition) {
      apply_preconditioner(A, pivots, r, q, z);
    } else {
      z = r;
    }
  };
  precondition();
  s = z;
  double rho = reduce(A, [&](int i) { return r[i] * z[i]; });
  for (int it = 1; it <= o.max_iterations; ++it) {
    multiply(A, s, t);
    const double st = reduce(A, [&](int i) { return s[i] * t[i]; });
    if (st <= 0) break;
    const double alpha = rho / st;
    for_slabs(A, [&](int lo, int hi) {
      for (int i = lo; i < hi; ++i) {
        x[i] += alpha * s[i];
        r[i] -= alpha * t[i];
      }
    });
    res.iterations = it;
    rnorm = max_abs(A, r);
    res.relative_residual = rnorm / bnorm;
    if (rnorm <= target) {
      res.converged = true;
      break;
    }
    precondition();
    const double rho_new = reduce(A, [&](int i) { return r[i] * z[i]; });
    const double beta = rho_new / rho;
    rho = rho_new;
    for_slabs(A, [&](int lo, int hi) {
      for (int i = lo; i < hi; ++i) s[i] = z[i] + beta * s[i];
    });
  }
  return res;
}

}  // namespace meniscus::fluid
