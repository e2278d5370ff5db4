// RLS operators of paper Eq. 8, 10 and 12-15.
#include "tracker/rls_value.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "base/check.hpp"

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
  // Per-code sums first (Eq. 13), then largest minus second largest (Eq. 15). Grouping by code
  // makes the result independent of the order of the terms (up to the round-off of each
  // code's own sum); ties between codes go to the smaller code.
  constexpr int kMaxCodes = 16;
  std::array<int, kMaxCodes> codes;
  std::array<double, kMaxCodes> sums;
  int n = 0;
  for (const WeightedRls& t : terms) {
    int i = 0;
    while (i < n && codes[i] != t.value.code) ++i;
    if (i == n) {
      MENISCUS_CHECK(n < kMaxCodes, "too many distinct codes in one RLS combination");
      codes[n] = t.value.code;
      sums[n++] = 0.0;
    }
    sums[i] += t.weight * t.value.d;
  }
  if (n == 0) return {};
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (sums[i] > sums[best] || (sums[i] == sums[best] && codes[i] < codes[best])) best = i;
  }
  if (n == 1) return {codes[0], sums[0]};  // no competing region: the plain weighted sum
  double second = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    if (i != best) second = std::max(second, sums[i]);
  }
  return {codes[best], sums[best] - second};
}

}  // namespace meniscus::tracker
