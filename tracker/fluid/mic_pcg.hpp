// Conjugate gradients preconditioned by modified incomplete Cholesky, MIC(0) (Bridson 2015,
// ch. 5), for the 7-point pressure system. The preconditioner is factored per slab of
// unknowns, ignoring couplings between slabs, so slabs run in parallel; the slabs and the
// order of every sum are fixed by the grid, not by the thread count, so the result is the
// same for any number of threads.
#pragma once

#include <array>
#include <vector>

namespace meniscus::fluid {

/// A symmetric 7-point matrix: diagonal and, per axis, the couplings to the lower and upper
/// neighbour (matrix entry -w, w >= 0). Unknowns are numbered so that a lower neighbour has
/// a smaller index.
struct PoissonSystem {
  std::vector<double> diag;
  std::array<std::vector<int>, 3> lo, hi;  ///< neighbour unknown or -1
  std::array<std::vector<double>, 3> w_lo, w_hi;
  std::vector<int> slab_start;  ///< slabs [slab_start[s], slab_start[s + 1]); last entry = size
  int size() const { return static_cast<int>(diag.size()); }
  void resize(int n);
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
