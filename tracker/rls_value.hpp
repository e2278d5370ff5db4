// The regional level set pair (r, d) of paper §3.3 and §4: a region code and a non-negative
// distance to the nearest interface. Scalar multiple and "+" (Eq. 8), "-" (Eq. 10), and the
// order-independent weighted combination of Eq. 12-15, which also serves material
// estimation with (m, d_S) pairs (§5.2).
#pragma once

#include <span>

namespace meniscus::tracker {

struct RlsValue {
  constexpr RlsValue() = default;
  constexpr RlsValue(int c, double dist) : code(c), d(static_cast<float>(dist)) {}

  int code = 0;     ///< region code r (or a material id m in §5.2)
  float d = 0.0f;   ///< distance to the nearest interface, >= 0 (float: half the bytes, ample precision)
  bool operator==(const RlsValue&) const = default;
};

/// a * (r, d) = (r, a d), a >= 0 (Eq. 8).
RlsValue scale(double a, RlsValue v);
/// Eq. 8: equal codes add; different codes cancel, the larger distance keeps its code.
RlsValue plus(RlsValue a, RlsValue b);
/// Eq. 10: (r1, |d1 - d2|) for equal codes, (r1, d1 + d2) otherwise; never negative.
RlsValue minus(RlsValue a, RlsValue b);

/// One term of a weighted combination: a value and its (interpolation) weight.
struct WeightedRls {
  RlsValue value;
  double weight;
};

/// Eq. 12-15: sum the weighted distances of each code, then the code with the largest sum
/// wins with distance (largest - second largest). The code does not depend on the order of
/// the terms, nor does the distance beyond the round-off of each code's sum. Ties between
/// codes go to the smaller code, so the result is deterministic.
RlsValue weighted_sum(std::span<const WeightedRls> terms);

/// The value seen from `code`'s side as an ordinary signed distance: +d inside `code`,
/// -d elsewhere (the two-phase view used by BFECC's correction and by high-order
/// interpolation).
inline double signed_towards(RlsValue v, int code) { return v.code == code ? v.d : -v.d; }

}  // namespace meniscus::tracker
