// Mass-proportional damping (C = c M) against its analytic decay: a free sphere's velocity and
// spin fall as e^(−c t) and the energy it loses is ½ m v0² (1 − e^(−2ct)) (+ the spin's share);
// a beam-joined pair vibrating along its axis, x'' + c x' + ω² x = 0, has an envelope falling as
// e^(−c t/2). The leapfrog with the damping applied as v ← e^(−c Δt/2) v in each half kick keeps
// both exactly: the step's determinant is e^(−c Δt), so each mode's amplitude shrinks by
// e^(−c Δt/2) per step.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/kernel/simulation.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/verify/test_models.h"

namespace {

using namespace brisance;

constexpr double kPi = 3.14159265358979323846;

TEST(DampingDecay, FreeSphereDecaysAsExpMinusCt) {
  Model m;
  m.material = verify::reference_material();
  m.material.damping_per_s = 1e5;
  const double r = 5e-5, rho = m.material.density_kg_m3;
  m.particles.add({0, 0, 0}, r, rho);
  const Vec3 v0{1.0, -2.0, 0.5}, w0{300.0, 0.0, -100.0};
  m.particles.set_velocity(0, v0);
  m.particles.set_angular_velocity(0, w0);
  const double dt = 1e-8;
  Simulation sim(m, {.dt_s = dt, .fracture = false, .contacts = false});
  sim.start();
  for (int s = 0; s < 1000; ++s) sim.step();
  const double t = sim.time_s(), decay = std::exp(-m.material.damping_per_s * t);
  ASSERT_NEAR(m.material.damping_per_s * t, 1.0, 1e-12);
  const ParticleStore& p = m.particles;
  EXPECT_NEAR(p.vx[0], decay * v0.x, 1e-12);
  EXPECT_NEAR(p.vy[0], decay * v0.y, 1e-12);
  EXPECT_NEAR(p.vz[0], decay * v0.z, 1e-12);
  EXPECT_NEAR(p.wx[0], decay * w0.x, 1e-12 * norm(w0));
  EXPECT_NEAR(p.wz[0], decay * w0.z, 1e-12 * norm(w0));
  // Energy removed: both kinetic energies times (1 − e^(−2ct)), with m = (4/3)πr³ρ, I = (2/5)mr².
  const double mass = 4.0 / 3.0 * kPi * r * r * r * rho, inertia = 0.4 * mass * r * r;
  const double e0 = 0.5 * mass * dot(v0, v0) + 0.5 * inertia * dot(w0, w0);
  const EnergyAccount e = sim.energy();
  EXPECT_NEAR(e.damping_dissipated_J, e0 * (1 - decay * decay), 1e-12 * e0);
  EXPECT_LT(e.balance_error, 1e-12);
}

TEST(DampingDecay, VibratingPairEnvelopeFallsAtHalfTheRate) {
  const double d = 1e-4;
  Model m = verify::two_particles({1, 0, 0}, d, verify::reference_material());
  // Axial mode of the pair: k = E w²/L = E d, reduced mass m/2.
  const double k = m.material.E_Pa * d;
  const double mass = m.material.density_kg_m3 * kPi * d * d * d / 6;
  const double omega = std::sqrt(k / (mass / 2)), period = 2 * kPi / omega;
  const double c = 4.0 / (20 * period);  // envelope e^(−2) after 20 periods: light damping
  m.material.damping_per_s = c;
  m.particles.vx[0] = -0.05;
  m.particles.vx[1] = 0.05;
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  const double dt = 0.02 * stable_timestep(m, adj, 0.0).dt_crit_s;
  Simulation sim(m, {.dt_s = dt, .fracture = false, .contacts = false});
  sim.start();
  // Peaks of the extension x = L − d, and the straight line through ln(peak) against time.
  std::vector<double> t_peak, ln_peak;
  double x_prev2 = 0, x_prev = 0;
  while (sim.time_s() < 20 * period) {
    sim.step();
    const double x = m.particles.px[1] - m.particles.px[0] - d;
    if (x_prev > x_prev2 && x_prev >= x && x_prev > 0) {
      t_peak.push_back(sim.time_s() - dt);
      ln_peak.push_back(std::log(x_prev));
    }
    x_prev2 = x_prev;
    x_prev = x;
  }
  ASSERT_GE(t_peak.size(), 18u);
  const std::size_t n = t_peak.size();
  double mt = 0, my = 0;
  for (std::size_t q = 0; q < n; ++q) mt += t_peak[q] / n, my += ln_peak[q] / n;
  double stt = 0, sty = 0;
  for (std::size_t q = 0; q < n; ++q) {
    stt += (t_peak[q] - mt) * (t_peak[q] - mt);
    sty += (t_peak[q] - mt) * (ln_peak[q] - my);
  }
  const double rate = -sty / stt;
  // Peaks are sampled at whole steps (ωΔt ≈ 0.02): each within 2e-4 of the true maximum.
  EXPECT_NEAR(rate / (c / 2), 1.0, 2e-3) << "envelope decay rate " << rate << " /s, c/2 = " << c / 2;
}

}  // namespace
