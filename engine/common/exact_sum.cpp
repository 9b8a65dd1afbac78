#include "engine/common/exact_sum.h"

#include <bit>
#include <cmath>
#include <limits>

namespace brisance {

namespace {
constexpr std::int64_t kRadix = std::int64_t{1} << 32;
constexpr std::int64_t kDigitMask = kRadix - 1;
constexpr std::int64_t kMaxPending = std::int64_t{1} << 30;
}  // namespace

void ExactSum::add(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  std::uint64_t mantissa = bits & ((std::uint64_t{1} << 52) - 1);
  const bool negative = (bits >> 63) != 0;
  if (biased == 0x7ff) {
    if (mantissa != 0)
      ++nan_;
    else if (negative)
      ++neg_inf_;
    else
      ++pos_inf_;
    return;
  }
  int exponent = -1074;  // subnormal: mantissa · 2^-1074
  if (biased != 0) {
    mantissa |= std::uint64_t{1} << 52;
    exponent = biased - 1075;
  } else if (mantissa == 0) {
    return;  // ±0
  }
  const int position = exponent - kLowBit;  // >= 64
  const int k = position >> 5;
  const unsigned __int128 shifted = static_cast<unsigned __int128>(mantissa) << (position & 31);
  const auto d0 = static_cast<std::int64_t>(shifted & kDigitMask);
  const auto d1 = static_cast<std::int64_t>((shifted >> 32) & kDigitMask);
  const auto d2 = static_cast<std::int64_t>(shifted >> 64);
  if (negative) {
    digit_[k] -= d0;
    digit_[k + 1] -= d1;
    digit_[k + 2] -= d2;
  } else {
    digit_[k] += d0;
    digit_[k + 1] += d1;
    digit_[k + 2] += d2;
  }
  if (++pending_ >= kMaxPending) normalize();
}

ExactSum& ExactSum::operator+=(const ExactSum& o) {
  // Both sides hold fewer than 2^30 pending adds, so after normalizing this one the digits of
  // the sum stay below 2^62.
  if (pending_ + o.pending_ + 1 > kMaxPending) normalize();
  for (int k = 0; k < kDigits; ++k) digit_[k] += o.digit_[k];
  pending_ += o.pending_ + 1;
  pos_inf_ += o.pos_inf_;
  neg_inf_ += o.neg_inf_;
  nan_ += o.nan_;
  return *this;
}

void ExactSum::normalize() {
  for (int k = 0; k + 1 < kDigits; ++k) {
    const std::int64_t carry = digit_[k] >> 32;  // floor division by 2^32
    digit_[k] -= carry * kRadix;
    digit_[k + 1] += carry;
  }
  pending_ = 0;
}

double ExactSum::value() const {
  if (nan_ > 0 || (pos_inf_ > 0 && neg_inf_ > 0)) return std::numeric_limits<double>::quiet_NaN();
  if (pos_inf_ > 0) return std::numeric_limits<double>::infinity();
  if (neg_inf_ > 0) return -std::numeric_limits<double>::infinity();
  ExactSum s = *this;
  s.normalize();
  const bool negative = s.digit_[kDigits - 1] < 0;
  if (negative) {
    for (auto& d : s.digit_) d = -d;
    s.normalize();
  }
  int top = kDigits - 1;
  while (top >= 0 && s.digit_[top] == 0) --top;
  if (top < 0) return 0.0;
  // The top three digits hold at least 65 significant bits; any non-zero digit below them only
  // breaks a tie, so it is folded into the lowest bit (a sticky bit) before the one rounding.
  const int low = top >= 2 ? top - 2 : 0;
  unsigned __int128 m = 0;
  for (int k = top; k >= low; --k) m = (m << 32) | static_cast<std::uint64_t>(s.digit_[k]);
  for (int k = 0; k < low; ++k)
    if (s.digit_[k] != 0) {
      m |= 1;
      break;
    }
  const double r = std::ldexp(static_cast<double>(m), 32 * low + kLowBit);
  return negative ? -r : r;
}

ExactSum::Words ExactSum::words() const {
  ExactSum s = *this;
  s.normalize();
  Words w{};
  for (int k = 0; k < kDigits; ++k) w[k] = s.digit_[k];
  w[kDigits] = pos_inf_;
  w[kDigits + 1] = neg_inf_;
  w[kDigits + 2] = nan_;
  return w;
}

ExactSum ExactSum::from_words(const Words& w) {
  ExactSum s;
  for (int k = 0; k < kDigits; ++k) s.digit_[k] = w[k];
  s.pos_inf_ = w[kDigits];
  s.neg_inf_ = w[kDigits + 1];
  s.nan_ = w[kDigits + 2];
  s.pending_ = kMaxPending - 1;  // unknown history: normalize before the next add
  s.normalize();
  return s;
}

}  // namespace brisance
