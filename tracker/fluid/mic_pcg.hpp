// Conjugate gradients preconditioned by modified incomplete Cholesky, MIC(0) (Bridson 2015,
// ch. 5), for the 7-point pressure system. The triangular solves of the preconditioner run
// as a wavefront over grid lines: line (j, k) needs only lines (j - 1, k) and (j, k - 1), so
// all lines with the same j + k go in parallel, and every value is computed exactly as the
// sequential solve computes it. Sums run over fixed chunks in a fixed order: the result is
// the same for any number of threads.
#pragma once

#include <array>
#include <vector>

namespace meniscus::fluid {

/// A symmetric 7-point matrix: diagonal and, per axis, the couplings to the lower and upper
/// neighbour (matrix entry -w, w >= 0). Unknowns are numbered along grid lines of x, lines in
/// (z, y) order, so a lower neighbour has a smaller index.
struct PoissonSystem {
  std::vector<double> diag;
  std::array<std::vector<int>, 3> lo, hi;  ///< neighbour unknown or -1
  std::array<std::vector<double>, 3> w_lo, w_hi;
  /// Line l holds unknowns [line_start[l], line_start[l + 1]); waves[w] .. waves[w + 1] index
  /// into wave_lines, the lines of one wavefront (equal j + k).
  std::vector<int> line_start, wave_start, wave_lines;
  int size() const { return static_cast<int>(diag.size()); }
  void resize(int n);
  /// Groups lines into wavefronts from each line's (j, k).
  void set_lines(const std::vector<int>& start, const std::vector<std::array<int, 2>>& jk);
};

struct PcgOptions {
  double tolerance = 1e-8;  ///< stop when max |residual| <= tolerance * max |b|
  int max_iterations = 2000;
  double tau = 0.97;    ///< MIC(0) modification weight
  double sigma = 0.25;  ///< pivot safeguard
  bool precondition = true;  ///< false: plain CG (for comparison)
};

struct PcgResult {
  int iterations = 0;
  double relative_residual = 0;
  bool converged = false;
};

/// Solves A x = b starting from x (a warm start; resized to zeros if it has the wrong size).
PcgResult solve_pcg(const PoissonSystem& A, const std::vector<double>& b, std::vector<double>& x,
                    const PcgOptions& options = {});

}  // namespace meniscus::fluid
