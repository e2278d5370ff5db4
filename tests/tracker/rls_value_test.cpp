// RLS operators: Eq. 8 and 10 as written, and the order independence of Eq. 12-15.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "tracker/rls_value.hpp"

namespace meniscus::tracker {
namespace {

TEST(RlsValue, PlusFollowsEquation8AndCommutes) {
  EXPECT_EQ(plus({1, 0.3}, {1, 0.2}), (RlsValue{1, 0.5}));
  EXPECT_EQ(plus({1, 0.3}, {2, 0.2}).code, 1);
  EXPECT_NEAR(plus({1, 0.3}, {2, 0.2}).d, 0.1, 1e-7);  // distances are stored as float
  EXPECT_EQ(plus({1, 0.2}, {2, 0.3}).code, 2);
  EXPECT_EQ(scale(0.5, {3, 0.8}), (RlsValue{3, 0.4}));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(0, 1);
  for (int i = 0; i < 1000; ++i) {
    const RlsValue a{int(rng() % 3), d(rng)}, b{int(rng() % 3), d(rng)};
    EXPECT_EQ(plus(a, b), plus(b, a));
    EXPECT_GE(plus(a, b).d, 0.0);
  }
}

TEST(RlsValue, MinusFollowsEquation10AndIsNeverNegative) {
  EXPECT_EQ(minus({1, 0.25}, {1, 0.75}), (RlsValue{1, 0.5}));
  EXPECT_EQ(minus({1, 0.25}, {2, 0.5}), (RlsValue{1, 0.75}));
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> d(0, 1);
  for (int i = 0; i < 1000; ++i) {
    const RlsValue a{int(rng() % 3), d(rng)}, b{int(rng() % 3), d(rng)};
    EXPECT_GE(minus(a, b).d, 0.0);
    EXPECT_EQ(minus(a, b).d, minus(b, a).d);  // commutative in the distance
    EXPECT_EQ(minus(a, b).code, a.code);
  }
}

TEST(RlsValue, WeightedSumIsIndependentOfOrder) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(0, 1);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<WeightedRls> terms(2 + rng() % 7);
    for (auto& t : terms) t = {{int(rng() % 4), d(rng)}, d(rng)};
    const RlsValue ref = weighted_sum(terms);
    EXPECT_GE(ref.d, 0.0);
    for (int p = 0; p < 20; ++p) {
      std::shuffle(terms.begin(), terms.end(), rng);
      const RlsValue r = weighted_sum(terms);
      EXPECT_EQ(r.code, ref.code);
      EXPECT_NEAR(r.d, ref.d, 1e-7);  // per-code sums in another order: round-off only
    }
  }
}

TEST(RlsValue, TwoCodesReduceToSignedDistanceInterpolation) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> d(0, 1);
  for (int trial = 0; trial < 500; ++trial) {
    std::array<WeightedRls, 8> terms;
    double wsum = 0, signed_sum = 0;
    for (auto& t : terms) {
      t = {{rng() % 2 ? 5 : 9, d(rng)}, d(rng)};
      wsum += t.weight;
    }
    for (auto& t : terms) {
      t.weight /= wsum;
      signed_sum += t.weight * signed_towards(t.value, 5);
    }
    const RlsValue r = weighted_sum(terms);
    EXPECT_NEAR(signed_towards(r, 5), signed_sum, 1e-7);  // float storage of the result
  }
}

TEST(RlsValue, DistanceIsZeroExactlyAtAnInterface) {
  // Midway between (1, d) and (2, d): the weighted distances cancel.
  const std::array<WeightedRls, 2> terms = {{{{1, 0.3}, 0.5}, {{2, 0.3}, 0.5}}};
  EXPECT_EQ(weighted_sum(terms).d, 0.0);
}

}  // namespace
}  // namespace meniscus::tracker
