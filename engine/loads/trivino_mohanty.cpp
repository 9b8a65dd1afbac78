#include "engine/loads/trivino_mohanty.h"

#include <cmath>
#include <sstream>

#include "engine/common/error.h"
#include "engine/loads/load_checks.h"

namespace brisance {

using load_checks::num;
using load_checks::require;

TrivinoMohanty::TrivinoMohanty(const TrivinoMohantyParameters& p) : p_(p) {
  require(std::isfinite(p.P_peak_Pa) && p.P_peak_Pa >= 0, "P_peak_Pa", p.P_peak_Pa, ">= 0");
  require(std::isfinite(p.m_u_per_s) && p.m_u_per_s > 0, "m_u_per_s", p.m_u_per_s, "> 0");
  require(std::isfinite(p.m_d_per_s) && p.m_d_per_s > 0, "m_d_per_s", p.m_d_per_s, "> 0");
  require(std::isfinite(p.b_ratio) && p.b_ratio >= 1, "b_ratio", p.b_ratio, ">= 1 (seed: 2)");
  require(p.alpha1 > 0 && p.alpha1 < 1, "alpha1", p.alpha1, "0 < alpha1 < 1");
  require(p.alpha2 > 0 && p.alpha2 < 1, "alpha2", p.alpha2, "0 < alpha2 < 1");
  const double k = std::sqrt(2.0) / 2 * std::exp(0.5);
  b_d_ = k * p.m_d_per_s;
  b_u_ = b_d_ / p.b_ratio;
  n_ = static_cast<int>(std::lround(k * p.b_ratio * p.m_u_per_s / p.m_d_per_s));
  require(n_ >= 1 && n_ <= 100000, "m_u_per_s", p.m_u_per_s,
          "such that n = round(0.5·√2·e^½·b_ratio·m_u/m_d) is in 1..100000");
  const double e = 1.0 / (2.0 * n_);
  const double a1 = std::pow(-std::log(p.alpha1), e);
  const double a2 = std::pow(-std::log(1 - p.alpha2), e);
  require(a1 > a2, "alpha2", p.alpha2, "alpha2 < 1 − alpha1 (the peak must come after t = 0)");
  t_u_ = a1 / b_u_;
  t_d_ = (a1 - a2) / b_u_;
  // d ln P/dt = 2n b_u (b_u (t_u − t))^{2n−1} − 2 b_d² (t − t_d) falls monotonically on
  // [t_d, t_u], from positive to negative: the maximum is its root.
  auto slope = [&](double t) {
    return 2.0 * n_ * b_u_ * std::pow(b_u_ * (t_u_ - t), 2 * n_ - 1) - 2 * b_d_ * b_d_ * (t - t_d_);
  };
  double lo = t_d_, hi = t_u_;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * t_u_; ++it) {
    const double mid = 0.5 * (lo + hi);
    (slope(mid) > 0 ? lo : hi) = mid;
  }
  t_max_s_ = 0.5 * (lo + hi);
}

double TrivinoMohanty::pressure_Pa(double t_s) const {
  if (!(t_s >= 0)) return 0.0;
  const double up = std::pow(std::abs(b_u_ * (t_s - t_u_)), 2 * n_);
  const double down = b_d_ * (t_s - t_d_);
  return p_.P_peak_Pa * std::exp(-up - down * down);
}

RectangularPulse::RectangularPulse(double P_peak_Pa, double duration_s)
    : P_peak_Pa_(P_peak_Pa), duration_s_(duration_s) {
  require(std::isfinite(P_peak_Pa) && P_peak_Pa >= 0, "P_peak_Pa", P_peak_Pa, ">= 0");
  require(std::isfinite(duration_s) && duration_s > 0, "pulse_duration_s", duration_s, "> 0");
}

}  // namespace brisance
