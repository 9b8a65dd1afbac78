// Dynamic verification: wave speed, objectivity under rigid rotation, energy conservation and
// the stability limit of the leapfrog.
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "engine/api/run_job.h"
#include "engine/api/verification.h"
#include "engine/kernel/beam_forces.h"
#include "engine/kernel/run_loop.h"
#include "engine/verify/cases.h"
#include "engine/verify/test_models.h"
#include "engine/verify/wave_bar.h"

namespace brisance::verify {

namespace {

Vec3 unit(Vec3 v) { return (1.0 / norm(v)) * v; }

/// Largest deformation measure over intact beams: |strain|, |θi|, |θj|, |twist|.
double max_deformation(const Model& m) {
  double worst = 0;
  for (std::size_t k = 0; k < m.beams.size(); ++k) {
    if (!m.beams.intact[k]) continue;
    const BeamDeformation d = beam_deformation(m.particles, m.beams, k);
    worst = std::max({worst, std::abs(d.length - m.beams.rest_length[k]) / m.beams.rest_length[k],
                      norm(d.theta_i), norm(d.theta_j), std::abs(d.twist)});
  }
  return worst;
}

Vec3 centroid(const ParticleStore& p) {
  Vec3 c;
  for (std::size_t i = 0; i < p.size(); ++i) c += p.position(i);
  return (1.0 / p.size()) * c;
}

}  // namespace

VerificationResult wave_speed() {
  VerificationResult r = started("wave_speed", "P-wave speed along a 4×4×120-cell FCC bar / analytic, m/s");
  const Material mat = reference_material();
  WaveBar bar = wave_bar();
  const WaveSpeedRun run = run_wave_bar(bar, 0.5);
  const double c = run.c_m_s, c_ref = bar.c_ref_m_s;
  conclude(r, c, c_ref, std::abs(c / c_ref - 1), 0.02, std::abs(c / c_ref - 1) <= 0.02);
  std::ostringstream note;
  note << "pulse-centroid arrival at 40 and 80 cells; " << bar.model.particles.size()
       << " particles, " << run.steps << " steps; reference from k = E w²/L, m = ρπd³/6 over "
          "the bar's bonds; bulk lattice √(12E/πρ) = "
       << bulk_fcc_wave_speed_m_s(mat.E_Pa, mat.density_kg_m3) << " m/s";
  r.note = note.str();
  return r;
}

VerificationResult rigid_rotation() {
  VerificationResult r = started("rigid_rotation", "max |strain|, |θ|, |twist| over beams after rotations and a spin");
  const double d = 1e-4;
  Material mat = reference_material();
  Model m = fcc_block(3, 3, 3, d, mat);
  ParticleStore& p = m.particles;
  const ParticleStore rest = p;
  const Vec3 c = centroid(rest);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, 1);
  double worst = 0;
  auto place = [&](Quat q) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.set_position(i, c + rotate(q, rest.position(i) - c));
      p.set_orientation(i, q);
    }
  };
  // Kinematic sweep: large rotations about random axes must leave every beam undeformed.
  for (double deg : {30.0, 90.0, 180.0, 270.0, 360.0}) {
    place(quat_from_rotation_vector((deg * M_PI / 180) * unit({g(rng), g(rng), g(rng)})));
    worst = std::max(worst, max_deformation(m));
  }
  // Dynamic: rotated by 90°, then spun at 10 rad/s (centrifugal strain ~1e-15) with fracture on.
  const Vec3 axis = unit({1, 2, 3});
  place(quat_from_rotation_vector((M_PI / 2) * unit({-1, 1, 0.5})));
  const Vec3 omega = 10.0 * axis;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.set_velocity(i, cross(omega, p.position(i) - c));
    p.set_angular_velocity(i, omega);
  }
  Simulation sim(m, {.dt_s = 0.5 * beam_dt_crit_s(m), .fracture = true, .contacts = true});
  sim.start();
  for (int s = 0; s < 2000; ++s) sim.step();
  worst = std::max(worst, max_deformation(m));
  conclude(r, worst, 0, worst, 1e-9, worst < 1e-9 && sim.broken_beams() == 0);
  std::ostringstream note;
  note << "rotations 30–360° about random axes, then 2000 steps spinning; broken beams: "
       << sim.broken_beams();
  r.note = note.str();
  return r;
}

VerificationResult energy_conservation() {
  VerificationResult r = started(
      "energy_conservation",
      "energy drift |<E>_last 10% − <E>_first 10%| / E0 over 1e4 undamped steps; oscillation "
      "against the leapfrog's (Δt²/8) Σ(|F|²/m + |T|²/I) and its (ω_max Δt)² bound");
  const double d = 1e-4;
  Material mat = reference_material();
  Model m = fcc_block(4, 4, 4, d, mat);
  ParticleStore& p = m.particles;
  const Bounds box = centre_bounds(p);
  const double zmin = box.lo.z, zmax = box.hi.z;
  // The block's fundamental shear shape: elastic vibration, no fracture.
  for (std::size_t i = 0; i < p.size(); ++i)
    p.vx[i] = 0.01 * std::sin(M_PI * (p.pz[i] - zmin) / (zmax - zmin));
  const double dt_crit = beam_dt_crit_s(m), dt = 0.5 * dt_crit;
  Simulation sim(m, {.dt_s = dt, .fracture = false, .contacts = true});
  sim.start();
  const double e0 = sim.energy().total_J();
  // For a linear system the leapfrog (velocity Verlet) keeps each mode's
  // ½v² + ½ω²x²(1 − (ωΔt)²/4) exactly, so the measured energy at a step exceeds that invariant
  // by (Δt²/8) Σ_modes ω⁴x² = (Δt²/8) Σ_particles (|F|²/m + |T|²/I): no drift, an oscillation of
  // O((ωΔt)²) whose size is known at every step. Started from rest positions (F = 0), E − E0
  // is that sum itself, and it is bounded by ε/(1 − ε)·E0 with ε = (ω_max Δt)²/4.
  auto shadow_excess = [&] {
    double s = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      s += (p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i] + p.fz[i] * p.fz[i]) * p.inv_mass[i] +
           (p.tx[i] * p.tx[i] + p.ty[i] * p.ty[i] + p.tz[i] * p.tz[i]) * p.inv_inertia[i];
    return dt * dt / 8 * s;
  };
  const int steps = 10000, every = 10, window = steps / 10 / every;
  std::vector<double> samples;
  double max_dev = 0, max_predicted = 0, max_mismatch = 0;
  const double excess0 = shadow_excess();
  while (sim.steps() < static_cast<std::uint64_t>(steps)) {
    for (int s = 0; s < every; ++s) sim.step();
    const double e = sim.energy().total_J();
    samples.push_back(e);
    const double predicted = shadow_excess() - excess0;
    max_dev = std::max(max_dev, std::abs(e - e0) / e0);
    max_predicted = std::max(max_predicted, predicted / e0);
    max_mismatch = std::max(max_mismatch, std::abs(e - e0 - predicted) / e0);
  }
  double first = 0, last = 0;
  for (int k = 0; k < window; ++k) {
    first += samples[k];
    last += samples[samples.size() - 1 - k];
  }
  const double drift = std::abs(last - first) / window / e0;
  const double eps = std::pow(2.0 / dt_crit * dt, 2) / 4;  // ω_max = 2/Δt_crit
  const double bound = eps / (1 - eps);
  // The oscillation must be the leapfrog's: its size predicted at every sample to 1e-4 of its
  // amplitude (8e-8 measured; what remains is the co-rotational nonlinearity and rounding).
  const bool shape = max_mismatch <= 1e-4 * max_dev && max_dev > 0;
  conclude(r, drift, 0, drift, 1e-4,
           sim.steps() == static_cast<std::uint64_t>(steps) && drift <= 1e-4 && shape &&
               max_dev <= bound);
  std::ostringstream note;
  note << p.size() << " particles, dt = 0.5 dt_crit; oscillation max |E−E0|/E0 = " << max_dev
       << " (leapfrog prediction " << max_predicted << ", largest mismatch " << max_mismatch
       << ", must be ≤ 1e-4 of the oscillation; bound (ω_max Δt)²/4/(1 − …) = " << bound << ")";
  r.note = note.str();
  return r;
}

VerificationResult stability_limit() {
  VerificationResult r = started("stability_limit", "max balance error at dt_safety 0.9 (1.1 must diverge)");
  const double d = 1e-4;
  Material mat = reference_material();
  auto run = [&](double safety, RunOutcome& out, std::uint64_t& steps) {
    Model m = fcc_block(3, 3, 3, d, mat);
    std::mt19937_64 rng(11);
    std::normal_distribution<double> g(0, 1);
    // Tiny random velocities put energy into every mode, the stiffest included.
    for (std::size_t i = 0; i < m.particles.size(); ++i) {
      m.particles.set_velocity(i, 1e-6 * Vec3{g(rng), g(rng), g(rng)});
      m.particles.set_angular_velocity(i, (1e-6 / d) * Vec3{g(rng), g(rng), g(rng)});
    }
    Simulation sim(m, {.dt_s = safety * beam_dt_crit_s(m), .fracture = false, .contacts = false});
    RunLoopSettings s;
    s.t_end_s = 3000 * sim.dt_s();
    s.max_energy_error = 5.0;  // leapfrog's energy error near the limit is large but bounded
    s.check_every_steps = 10;
    out = run_until(sim, s);
    steps = sim.steps();
  };
  RunOutcome below, above;
  std::uint64_t steps_below = 0, steps_above = 0;
  run(0.9, below, steps_below);
  run(1.1, above, steps_above);
  // The job guard: dt_safety > 1 without "unsafe" is refused before anything runs.
  bool refused = false;
  std::string refusal;
  try {
    run_job({{"scene", {{"kind", "box"}, {"size_mm", {0.5, 0.5, 0.5}}, {"packing", "fcc"}}},
             {"run", {{"dt_safety", 1.1}, {"t_end_us", 0.01}}}});
  } catch (const InputError& e) {
    refused = std::string(e.what()).find("dt_crit") != std::string::npos &&
              e.pointer() == "/run/dt_safety";
    refusal = e.what();
  } catch (const std::exception& e) {
    refusal = e.what();
  }
  const bool caught = above.status == RunStatus::unstable || above.status == RunStatus::non_finite;
  conclude(r, below.max_balance_error, 0, below.max_balance_error, 5.0,
           below.status == RunStatus::completed && caught && refused);
  std::ostringstream note;
  note << "0.9: " << to_string(below.status) << " after " << steps_below << " steps; 1.1: "
       << to_string(above.status) << " at step " << steps_above << "; guard: "
       << (refused ? "refused" : "NOT refused") << " (" << refusal << ")";
  r.note = note.str();
  return r;
}

}  // namespace brisance::verify
