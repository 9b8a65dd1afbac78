#pragma once
// An exact sum of doubles: a fixed-point accumulator wide enough for every finite double (and
// for scalings down to 2^-64 of the smallest), so the same values added in any order or grouping
// — any thread count, any rank count — hold the same exact value, and value() rounds it once.
// Floating-point addition is not associative, so an ordinary sum of per-block partials depends on
// how the blocks are spread over ranks; this one does not.
//
// The value is Σ_k digit[k] · 2^(32k + kLowBit) with 32-bit digits in signed 64-bit slots: an
// add() touches at most three digits by less than 2^32 each, so 2^30 adds (or accumulators
// combined with +=) fit before the carries are propagated.
#include <array>
#include <cstdint>

namespace brisance {

class ExactSum {
 public:
  static constexpr int kDigits = 69;
  /// Weight of the lowest digit's lowest bit: 2^-1074 (the smallest subnormal) times 2^-64.
  static constexpr int kLowBit = -1074 - 64;
  /// Digits plus the counts of +inf, −inf and NaN terms: what combine_words() adds up.
  static constexpr int kWords = kDigits + 3;
  using Words = std::array<std::int64_t, kWords>;

  ExactSum() = default;
  explicit ExactSum(double x) { add(x); }

  void add(double x);
  ExactSum& operator+=(double x) {
    // add(±0) changes nothing; testing here spares the call for the many zero terms (members
    // without a touching pair in a contact pass).
    if (x != 0) add(x);
    return *this;
  }
  ExactSum& operator+=(const ExactSum& o);

  /// The sum rounded to the nearest double (NaN if a term was NaN or both infinities were added,
  /// ±inf if an infinite term was added or the sum overflows).
  double value() const;

  /// The accumulator as words whose element-wise int64 sum over up to 2^30 accumulators is the
  /// words of their exact sum (what an MPI_SUM reduction of MPI_INT64_T computes).
  Words words() const;
  static ExactSum from_words(const Words& w);

  bool operator==(const ExactSum& o) const { return words() == o.words(); }

 private:
  void normalize();  // propagates carries: digits in [0, 2^32) except the signed top one
  std::array<std::int64_t, kDigits> digit_{};
  std::int64_t pending_ = 0;  // adds since the last normalize()
  std::int64_t pos_inf_ = 0, neg_inf_ = 0, nan_ = 0;
};

}  // namespace brisance
