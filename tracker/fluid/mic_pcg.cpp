// MIC(0)-PCG with wavefront-parallel triangular solves and deterministic reductions.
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

void PoissonSystem::set_lines(const std::vector<int>& start, const std::vector<std::array<int, 2>>& jk) {
  line_start = start;
  int waves = 0;
  for (const auto& c : jk) waves = std::max(waves, c[0] + c[1] + 1);
  wave_start.assign(waves + 1, 0);
  for (const auto& c : jk) ++wave_start[c[0] + c[1] + 1];
  for (int w = 0; w < waves; ++w) wave_start[w + 1] += wave_start[w];
  wave_lines.assign(jk.size(), 0);
  std::vector<int> fill(wave_start.begin(), wave_start.end() - 1);
  for (size_t l = 0; l < jk.size(); ++l) wave_lines[fill[jk[l][0] + jk[l][1]]++] = static_cast<int>(l);
}

namespace {

constexpr int kChunk = 4096;  // reduction chunk: fixed, so sums do not depend on the threads

int chunks(int n) { return (n + kChunk - 1) / kChunk; }

template <class F>
void for_chunks(int n, F&& f) {
  tbb::parallel_for(0, chunks(n), [&](int c) { f(c * kChunk, std::min(n, (c + 1) * kChunk)); });
}

template <class F>
double reduce(int n, F&& term) {
  std::vector<double> part(chunks(n), 0.0);
  for_chunks(n, [&](int b, int e) {
    double sum = 0;
    for (int i = b; i < e; ++i) sum += term(i);
    part[b / kChunk] = sum;
  });
  double total = 0;
  for (double p : part) total += p;
  return total;
}

double max_abs(const std::vector<double>& v) {
  const int n = static_cast<int>(v.size());
  std::vector<double> part(chunks(n), 0.0);
  for_chunks(n, [&](int b, int e) {
    double m = 0;
    for (int i = b; i < e; ++i) m = std::max(m, std::abs(v[i]));
    part[b / kChunk] = m;
  });
  return part.empty() ? 0.0 : *std::max_element(part.begin(), part.end());
}

void multiply(const PoissonSystem& A, const std::vector<double>& x, std::vector<double>& y) {
  for_chunks(A.size(), [&](int b, int e) {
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

// Runs f(first, last) on every line, wave after wave (forward) or in reverse.
template <class F>
void for_waves(const PoissonSystem& A, bool forward, F&& f) {
  const int waves = static_cast<int>(A.wave_start.size()) - 1;
  for (int s = 0; s < waves; ++s) {
    const int w = forward ? s : waves - 1 - s;
    tbb::parallel_for(A.wave_start[w], A.wave_start[w + 1], [&](int q) {
      const int l = A.wave_lines[q];
      f(A.line_start[l], A.line_start[l + 1]);
    });
  }
}

// Inverse pivots of MIC(0).
std::vector<double> factor(const PoissonSystem& A, const PcgOptions& o) {
  std::vector<double> p(A.size(), 0.0);
  for_waves(A, true, [&](int b, int e) {
    for (int i = b; i < e; ++i) {
      double d = A.diag[i];
      for (int a = 0; a < 3; ++a) {
        const int l = A.lo[a][i];
        if (l < 0) continue;
        const double wp = A.w_lo[a][i] * p[l];
        d -= wp * wp;
        double off = 0;
        for (int c = 0; c < 3; ++c) {
          if (c != a && A.hi[c][l] >= 0) off += A.w_hi[c][l];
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
  for_waves(A, true, [&](int b, int e) {
    for (int i = b; i < e; ++i) {
      double t = r[i];
      for (int a = 0; a < 3; ++a) {
        const int l = A.lo[a][i];
        if (l >= 0) t += A.w_lo[a][i] * p[l] * q[l];
      }
      q[i] = t * p[i];
    }
  });
  for_waves(A, false, [&](int b, int e) {
    for (int i = e - 1; i >= b; --i) {
      double t = q[i];
      for (int a = 0; a < 3; ++a) {
        const int h = A.hi[a][i];
        if (h >= 0) t += A.w_hi[a][i] * p[i] * z[h];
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
  const double bnorm = max_abs(b);
  std::vector<double> r(n), z(n), q(n), s(n), t(n);
  multiply(A, x, t);
  for_chunks(n, [&](int lo, int hi) {
    for (int i = lo; i < hi; ++i) r[i] = b[i] - t[i];
  });
  const double target = o.tolerance * bnorm;
  double rnorm = max_abs(r);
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
  double rho = reduce(n, [&](int i) { return r[i] * z[i]; });
  for (int it = 1; it <= o.max_iterations; ++it) {
    multiply(A, s, t);
    const double st = reduce(n, [&](int i) { return s[i] * t[i]; });
    if (st <= 0) break;
    const double alpha = rho / st;
    for_chunks(n, [&](int lo, int hi) {
      for (int i = lo; i < hi; ++i) {
        x[i] += alpha * s[i];
        r[i] -= alpha * t[i];
      }
    });
    res.iterations = it;
    rnorm = max_abs(r);
    res.relative_residual = rnorm / bnorm;
    if (rnorm <= target) {
      res.converged = true;
      break;
    }
    precondition();
    const double rho_new = reduce(n, [&](int i) { return r[i] * z[i]; });
    const double beta = rho_new / rho;
    rho = rho_new;
    for_chunks(n, [&](int lo, int hi) {
      for (int i = lo; i < hi; ++i) s[i] = z[i] + beta * s[i];
    });
  }
  return res;
}

}  // namespace meniscus::fluid
