#pragma once
// Borehole pressure histories P(t), t measured from the arrival of the detonation front.
//
// TrivinoMohanty is the function of Trivino & Mohanty (2009) as used by the seed (Paper I
// Eqs. 1–3 and its Abaqus VUAMP listing, DESIGN §3.6):
//   P(t) = P_peak · exp(−(b_u (t − t_u))^{2n}) · exp(−(b_d (t − t_d))²)
//   b_d = (√2/2) e^{1/2} m_d,  b_u = b_d / b_ratio,  n = round((√2/2) e^{1/2} b_ratio m_u/m_d)
//   t_u = (−ln α1)^{1/2n} / b_u,  t_d = ((−ln α1)^{1/2n} − (−ln(1 − α2))^{1/2n}) / b_u.
// What the formula implies (checked by tests/loads/test_trivino_mohanty.cpp):
//   P(0) = α1 · exp(−(b_d t_d)²) · P_peak ≈ α1 P_peak (the "error at t = 0");
//   P(t_d) = (1 − α2) P_peak exactly (the "error at the peak time");
//   the true maximum lies a little after t_d (ln P is concave between t_d and t_u), within α2
//   of P_peak: for the defaults t_d = 0.59 µs, t_max ≈ 1.0 µs (the seed's "rise time ≈ 1 µs"),
//   P_max ≈ 0.9998 P_peak; the decay is the Gaussian of width 1/b_d ≈ 34 µs until the flat top
//   of the rise term collapses near 2 t_u ≈ 137 µs.
// The VUAMP listing declares n, nn and m_ratio by Fortran's implicit typing as integers, which
// truncates n to 419; DESIGN §3.6 rounds the real expression (420). We follow DESIGN: the two
// differ in P by < 1e-3 of P_peak over the first microseconds.
#include <limits>

namespace brisance {

struct TrivinoMohantyParameters {
  double P_peak_Pa = 85e6;  ///< 35 / 85 / 166 MPa for 6 / 12 / 20 g/m PETN
  double m_u_per_s = 45e5;  ///< maximum rise rate parameter
  double m_d_per_s = 25e3;  ///< maximum decay rate parameter
  double b_ratio = 2;       ///< b_u = b_d / b_ratio, ≥ 2 per Trivino & Mohanty
  double alpha1 = 1e-6;     ///< relative error at t = 0
  double alpha2 = 1e-2;     ///< relative error at the peak time t_d
};

class TrivinoMohanty {
 public:
  /// Throws InputError naming the field ("/load/<name>") for out-of-range parameters.
  explicit TrivinoMohanty(const TrivinoMohantyParameters& p = {});
  /// P(t); 0 before the front arrives (t < 0).
  double pressure_Pa(double t_s) const;
  double operator()(double t_s) const { return pressure_Pa(t_s); }

  /// Time and value of the true maximum of P (found by bisection on d ln P/dt).
  double peak_time_s() const { return t_max_s_; }
  double peak_pressure_Pa() const { return pressure_Pa(t_max_s_); }

  double b_u_per_s() const { return b_u_; }
  double b_d_per_s() const { return b_d_; }
  int n() const { return n_; }
  double t_u_s() const { return t_u_; }
  double t_d_s() const { return t_d_; }
  const TrivinoMohantyParameters& parameters() const { return p_; }

 private:
  TrivinoMohantyParameters p_;
  double b_u_ = 0, b_d_ = 0, t_u_ = 0, t_d_ = 0, t_max_s_ = 0;
  int n_ = 1;
};

/// P_peak for a duration from the front arrival (the seed's "simple pulse", 1 µs by default).
class RectangularPulse {
 public:
  RectangularPulse(double P_peak_Pa, double duration_s = 1e-6);
  double pressure_Pa(double t_s) const { return t_s >= 0 && t_s < duration_s_ ? P_peak_Pa_ : 0.0; }
  double operator()(double t_s) const { return pressure_Pa(t_s); }
  double peak_time_s() const { return 0; }
  double peak_pressure_Pa() const { return P_peak_Pa_; }
  double duration_s() const { return duration_s_; }

 private:
  double P_peak_Pa_, duration_s_;
};

}  // namespace brisance
