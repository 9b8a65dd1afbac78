#include "engine/verify/wave_bar.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "engine/loads/point_force.h"
#include "engine/verify/reference_beam.h"
#include "engine/verify/test_models.h"

namespace brisance::verify {

double axial_wave_speed_z_m_s(const Model& m) {
  // Written from the inputs (E, the section's side w, ρ, the radii and the rest positions), not
  // from the kernel's beam_stiffness or the store's masses, so that it can referee them.
  const ParticleStore& p = m.particles;
  const double E = m.material.E_Pa, w = m.section.width_m;
  double k_dz2 = 0, mass = 0;
  for (std::size_t b = 0; b < m.beams.size(); ++b) {
    const double dz = p.pz[m.beams.j[b]] - p.pz[m.beams.i[b]];
    k_dz2 += reference_beam(E, m.material.nu, w, m.beams.rest_length[b],
                            m.beams.stiffness_factor[b]).axial_N_m * dz * dz;
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    mass += sphere_mass_kg(p.radius[i], m.material.density_kg_m3);
  return std::sqrt(k_dz2 / mass);
}

double bulk_fcc_wave_speed_m_s(double E_Pa, double density_kg_m3) {
  return std::sqrt(12.0 * E_Pa / (3.14159265358979323846 * density_kg_m3));
}

WaveBar wave_bar() {
  const double d = 1e-4;
  WaveBar bar{.model = fcc_block(4, 4, 120, d, reference_material())};
  const Model& m = bar.model;
  bar.cell_m = d * std::sqrt(2.0);
  bar.zmin_m = centre_bounds(m.particles).lo.z;
  bar.c_ref_m_s = axial_wave_speed_z_m_s(m);
  bar.pulse_s = 30 * bar.cell_m / bar.c_ref_m_s;  // dispersion below 0.2 %
  bar.dt_crit_s = beam_dt_crit_s(m);
  return bar;
}

std::unique_ptr<Load> sin2_pulse_z(std::vector<std::uint32_t> face, double F0_N, double tau_s) {
  return std::make_unique<PointForces>(std::move(face), [tau_s, F0_N](double t, std::size_t) {
    const double s = t < tau_s ? std::sin(M_PI * t / tau_s) : 0.0;
    return Vec3{0, 0, F0_N * s * s};
  });
}

void PulseArrival::sample(double t_s, const ParticleStore& p) {
  for (int s = 0; s < 2; ++s) {
    if (t_s > station_[s].window_end_s) continue;
    double v = 0;
    for (std::uint32_t i : station_[s].particles) v += p.vz[i];
    v /= station_[s].particles.size();
    sum_tv_[s] += t_s * v;
    sum_v_[s] += v;
  }
}

double PulseArrival::speed_m_s() const {
  const double t1 = sum_tv_[0] / sum_v_[0], t2 = sum_tv_[1] / sum_v_[1];
  return (station_[1].z_m - station_[0].z_m) / (t2 - t1);
}

double PulseArrival::last_window_end_s() const {
  return std::max(station_[0].window_end_s, station_[1].window_end_s);
}

WaveSpeedRun run_wave_bar(WaveBar& bar, double dt_safety, const WaveStepHook& after_step) {
  ParticleStore& p = bar.model.particles;
  const double a = bar.cell_m, zmin = bar.zmin_m, c_ref = bar.c_ref_m_s, tau = bar.pulse_s;
  std::vector<std::uint32_t> face;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    if (p.pz[i] < zmin + 0.25 * a) face.push_back(i);
  WaveSpeedRun run{.dt_s = dt_safety * bar.dt_crit_s};
  Simulation sim(bar.model, {.dt_s = run.dt_s, .fracture = false, .contacts = false});
  sim.add_load(sin2_pulse_z(face, 1e-3, tau));
  // Stations at 40 and 80 cells, each windowed to its incoming pulse, before the far-end
  // reflection arrives.
  PulseArrival::Station station[2];
  for (int s = 0; s < 2; ++s) {
    station[s].z_m = zmin + (s ? 80 : 40) * a;
    station[s].window_end_s = (station[s].z_m - zmin) / c_ref + tau + 10 * a / c_ref;
    for (std::uint32_t i = 0; i < p.size(); ++i)
      if (std::abs(p.pz[i] - station[s].z_m) < 0.25 * a) station[s].particles.push_back(i);
  }
  PulseArrival arrival(std::move(station[0]), std::move(station[1]));
  const double t_stop = (80 * a) / c_ref + tau + 10 * a / c_ref;  // the far window's end
  const auto t0 = std::chrono::steady_clock::now();
  sim.start();
  while (sim.time_s() < t_stop) {
    sim.step();
    arrival.sample(sim.time_s(), p);
    if (after_step && !after_step(sim)) {
      run.stopped = true;
      break;
    }
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.steps = sim.steps();
  if (run.stopped) {
    run.c_m_s = run.final_balance_error = NAN;
  } else {
    run.final_balance_error = sim.energy().balance_error;
    run.c_m_s = arrival.speed_m_s();
  }
  return run;
}

}  // namespace brisance::verify
