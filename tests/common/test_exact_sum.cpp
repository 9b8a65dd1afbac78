// ExactSum: the same value for any order and grouping of the terms, rounded once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "engine/common/exact_sum.h"

namespace brisance {
namespace {

ExactSum sum_of(const std::vector<double>& v) {
  ExactSum s;
  for (double x : v) s.add(x);
  return s;
}

TEST(ExactSum, CancellationLosesNothing) {
  // A left-to-right double sum gives 0 here; the exact sum is 1.
  EXPECT_EQ(sum_of({1e16, 1.0, -1e16}).value(), 1.0);
  EXPECT_EQ(sum_of({1e300, 1e-300, -1e300}).value(), 1e-300);
  // 2^53 + 1 + 1 = 2^53 + 2 is a double; adding the ones one by one to a double loses both.
  const double big = 9007199254740992.0;
  EXPECT_EQ(sum_of({big, 1.0, 1.0}).value(), big + 2.0);
}

TEST(ExactSum, RoundsTheExactSumOnce) {
  // 1e7 copies of the double nearest 0.1 sum to 1e6 + 5.55e-11, which rounds to 1e6 exactly;
  // a running double sum drifts to 999999.9998389754.
  ExactSum s;
  for (int k = 0; k < 10000000; ++k) s.add(0.1);
  EXPECT_EQ(s.value(), 1e6);
  // Subnormals are exact too.
  const double tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(sum_of({tiny, tiny, tiny}).value(), 3 * tiny);
  EXPECT_EQ(sum_of({-2.5, 1.25}).value(), -1.25);
  EXPECT_EQ(sum_of({}).value(), 0.0);
}

TEST(ExactSum, AnyOrderAndGroupingGivesTheSameBits) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-60, 60);
  std::vector<double> v(20000);
  for (double& x : v) x = std::ldexp(mantissa(rng), exponent(rng));
  const ExactSum ref = sum_of(v);
  for (int trial = 0; trial < 5; ++trial) {
    std::shuffle(v.begin(), v.end(), rng);
    // Split into uneven groups, sum each, combine the groups: as blocks over ranks would.
    ExactSum total;
    std::size_t at = 0;
    while (at < v.size()) {
      const std::size_t n = std::min<std::size_t>(v.size() - at, 1 + rng() % 3000);
      ExactSum part;
      for (std::size_t k = at; k < at + n; ++k) part.add(v[k]);
      total += part;
      at += n;
    }
    EXPECT_EQ(total.value(), ref.value());
    EXPECT_TRUE(total == ref);
  }
  // A plain double sum of the same shuffles does depend on the order (what this class fixes).
  double a = 0, b = 0;
  for (double x : v) a += x;
  std::reverse(v.begin(), v.end());
  for (double x : v) b += x;
  EXPECT_NE(a, b);
}

TEST(ExactSum, WordsAddUpLikeAccumulators) {
  // What an MPI integer sum of the words does: element-wise int64 addition.
  const ExactSum a = sum_of({3.5, -1e-200, 7e100}), b = sum_of({-7e100, 2.25, 1e-200});
  ExactSum::Words wa = a.words(), wb = b.words(), w{};
  for (int k = 0; k < ExactSum::kWords; ++k) w[k] = wa[k] + wb[k];
  ExactSum c = a;
  c += b;
  EXPECT_EQ(ExactSum::from_words(w).value(), 5.75);
  EXPECT_TRUE(ExactSum::from_words(w) == c);
}

TEST(ExactSum, NonFiniteTermsPropagate) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(sum_of({1.0, inf}).value(), inf);
  EXPECT_EQ(sum_of({1.0, -inf}).value(), -inf);
  EXPECT_TRUE(std::isnan(sum_of({inf, -inf}).value()));
  EXPECT_TRUE(std::isnan(sum_of({1.0, std::nan("")}).value()));
  EXPECT_EQ(sum_of({1e308, 1e308}).value(), inf);  // overflow of the rounded sum
}

}  // namespace
}  // namespace brisance
