// RLS operators of paper Eq. 8, 10 and 12-15.
#include "tracker/rls_value.hpp"

#include <array>
#include <cmath>

#include "tracker/check.hpp"

namespace meniscus::tracker {

RlsValue scale(double a, RlsValue v) { return {v.code, a * v.d}; }

RlsValue plus(RlsValue a, RlsValue b) {
  if (a.code == b.code) return {a.code, a.d + b.d};
  if (a.d > b.d || (a.d == b.d && a.code < b.code)) return {a.code, a.d - b.d};
  return {b.code, b.d - a.d};
}

RlsValue minus(RlsValue a, RlsValue b) {
  if (a.code == b.code) return {a.code, std::abs(a.d - b.d)};
  return {a.code, std::abs(a.d + b.d)};
}

RlsValue weighted_sum(std::span<const WeightedRls> terms) {
  // Terms are put in a canonical order (code, then weighted distance) before summing, so
  // that every permutation of the input gives bit-identical sums: the combination is
  // order-independent exactly, not just up to round-off.
  constexpr size_t kMaxTerms = 128;
  MENISCUS_CHECK(terms.size() <= kMaxTerms, "too many terms in one RLS combination");
  std::array<std::pair<int, double>, kMaxTerms> t;
  const size_t n = terms.size();
  for (size_t i = 0; i < n; ++i) t[i] = {terms[i].value.code, terms[i].weight * terms[i].value.d};
  for (size_t i = 1; i < n; ++i) {  // insertion sort: stencils are small
    for (size_t j = i; j > 0 && t[j] < t[j - 1]; --j) std::swap(t[j], t[j - 1]);
  }
  if (n == 0) return {};
  int best_code = 0, codes = 0;
  double best = 0.0, second = 0.0;
  for (size_t i = 0; i < n;) {
    const int code = t[i].first;
    double sum = 0.0;
    for (; i < n && t[i].first == code; ++i) sum += t[i].second;
    // Codes arrive ascending, so ">" keeps the smaller code on a tie.
    if (codes == 0 || sum > best) {
      if (codes > 0) second = best;
      best = sum, best_code = code;
    } else if (codes == 1 || sum > second) {
      second = sum;
    }
    ++codes;
  }
  // With a single code there is no competing region: its distance is the plain weighted sum.
  return {best_code, codes > 1 ? best - second : best};
}

}  // namespace meniscus::tracker
