// Bond damping against the damped harmonic oscillator: a bonded pair's stretch and twist
// oscillations decay as exp(−γt/2) at the frequency √(ω0² − γ²/4).
#include <cmath>
#include <sstream>
#include <vector>

#include "engine/api/verification.h"
#include "engine/kernel/beam_forces.h"
#include "engine/kernel/simulation.h"
#include "engine/verify/cases.h"
#include "engine/verify/test_models.h"

namespace brisance::verify {

namespace {

struct Decay {
  double rate_per_s = 0;      ///< fitted decay rate of the peak amplitudes
  double omega_rad_s = 0;     ///< from the mean spacing of the peaks
  double balance_error = 0;   ///< energy balance at the end (the dashpots' work booked)
  double dissipated_share = 0;  ///< bond_damping_dissipated_J / initial energy
  int peaks = 0;
};

/// Least-squares slope of y over x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k]; sy += y[k]; sxx += x[k] * x[k]; sxy += x[k] * y[k];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/// Runs the pair for `periods` undamped periods of ω0 and fits the peaks of `measure(model)`.
template <class Measure>
Decay run_pair(Model& m, double omega0, double periods, Measure&& measure) {
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  // A small step, so the leapfrog's own errors (O(ω Δt)², O(γ Δt)) stay far below the tolerance.
  const double dt = 0.01 * (2.0 / omega0);
  Simulation sim(m, {.dt_s = dt, .fracture = false, .contacts = false});
  sim.start();
  const double e0 = sim.energy().total_J();
  const auto steps = static_cast<std::uint64_t>(periods * 2 * M_PI / omega0 / dt);
  std::vector<double> t_peak, ln_peak;
  double prev2 = 0, prev1 = measure(m);
  for (std::uint64_t s = 0; s < steps; ++s) {
    sim.step();
    const double now = measure(m);
    if (s >= 1 && prev1 > prev2 && prev1 >= now && prev1 > 0) {
      // Parabola through the three samples around the maximum: its vertex.
      const double denom = prev2 - 2 * prev1 + now;
      const double shift = denom != 0 ? 0.5 * (prev2 - now) / denom : 0.0;
      t_peak.push_back(sim.time_s() - (1.0 - shift) * dt);
      ln_peak.push_back(std::log(prev1 - 0.25 * (prev2 - now) * shift));
    }
    prev2 = prev1;
    prev1 = now;
  }
  Decay d;
  d.peaks = static_cast<int>(t_peak.size());
  if (d.peaks >= 3) {
    d.rate_per_s = -slope(t_peak, ln_peak);
    d.omega_rad_s = 2 * M_PI * (d.peaks - 1) / (t_peak.back() - t_peak.front());
  }
  const EnergyAccount e = sim.energy();
  d.balance_error = e.balance_error;
  d.dissipated_share = e.bond_damping_dissipated_J / e0;
  return d;
}

}  // namespace

VerificationResult bond_damping() {
  VerificationResult r = started(
      "bond_damping", "decay rate of a bonded pair's stretch and twist peaks / (γ/2), worst of the two");
  const double d = 1e-4;
  const Vec3 e = [] {
    const Vec3 v{0.3, -0.5, 0.8};
    return (1.0 / norm(v)) * v;
  }();
  Material mat = reference_material();
  Model axial = two_particles(e, d, mat);
  const double mass = 1.0 / axial.particles.inv_mass[0];
  const double inertia = 1.0 / axial.particles.inv_inertia[0];
  const BeamStiffness k = beam_stiffness(axial.section, d, 1.0);
  // Stretch: reduced mass m/2 on the axial spring; twist: reduced inertia I/2 on the torsion.
  const double omega_axial = std::sqrt(k.axial / (0.5 * mass));
  const double omega_twist = std::sqrt(k.torsion / (0.5 * inertia));
  const double zeta = 0.05;  // γ = 2ζω0: a damping ratio of 5 %, some 12 visible periods
  auto rel_error = [](double got, double want) { return std::abs(got / want - 1); };

  // Stretch: the ends move apart along e (no rigid translation, which is not damped), no spin.
  const double gamma_axial = 2 * zeta * omega_axial;
  axial.material.bond_damping_per_s = gamma_axial;
  axial.particles.set_velocity(0, -5e-4 * e);
  axial.particles.set_velocity(1, 5e-4 * e);
  const Decay a = run_pair(axial, omega_axial, 12, [&](const Model& m) {
    return dot(m.particles.position(1) - m.particles.position(0), e) - d;
  });
  // Twist: opposite spins about the chord.
  Model twist = two_particles(e, d, mat);
  const double gamma_twist = 2 * zeta * omega_twist;
  twist.material.bond_damping_per_s = gamma_twist;
  twist.particles.set_angular_velocity(0, -1e-1 * e);
  twist.particles.set_angular_velocity(1, 1e-1 * e);
  const Decay t = run_pair(twist, omega_twist, 12, [&](const Model& m) {
    return beam_deformation(m.particles, m.beams, 0).twist;
  });

  const double err_rate = std::max(rel_error(a.rate_per_s, 0.5 * gamma_axial),
                                   rel_error(t.rate_per_s, 0.5 * gamma_twist));
  const double err_omega =
      std::max(rel_error(a.omega_rad_s, omega_axial * std::sqrt(1 - zeta * zeta)),
               rel_error(t.omega_rad_s, omega_twist * std::sqrt(1 - zeta * zeta)));
  const double balance = std::max(a.balance_error, t.balance_error);
  const double tol = 0.01;
  // The energy the oscillators lose must reappear as bond damping dissipation.
  const bool booked = balance < 1e-3 && a.dissipated_share > 0.9 && t.dissipated_share > 0.9;
  conclude(r, 1.0 + err_rate, 1.0, err_rate, tol,
           err_rate <= tol && err_omega <= tol && booked && a.peaks >= 10 && t.peaks >= 10);
  std::ostringstream note;
  // The leapfrog's own decay rate is −ln(1 − γΔt)/(2Δt) = (γ/2)(1 + γΔt/2 + …): 0.1 % here.
  note << "ζ = 0.05, dt = 0.02/ω0; stretch rate " << a.rate_per_s << " vs " << 0.5 * gamma_axial
       << " 1/s, twist " << t.rate_per_s << " vs " << 0.5 * gamma_twist
       << " 1/s; damped frequency error " << err_omega << "; energy balance " << balance
       << ", dissipated share " << a.dissipated_share << " / " << t.dissipated_share;
  r.note = note.str();
  return r;
}

}  // namespace brisance::verify
