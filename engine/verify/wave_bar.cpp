#include "engine/verify/wave_bar.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "engine/kernel/beam_forces.h"
#include "engine/loads/point_force.h"
#include "engine/verify/test_models.h"

namespace brisance::verify {

double axial_wave_speed_z_m_s(const Model& m) {
  double k_dz2 = 0, mass = 0;
  for (std::size_t b = 0; b < m.beams.size(); ++b) {
    const double dz = m.beams.rest_length[b] * m.beams.az[b];
    k_dz2 += beam_stiffness(m.section, m.beams.rest_length[b], m.beams.stiffness_factor[b]).axial *
             dz * dz;
  }
  for (std::size_t i = 0; i < m.particles.size(); ++i) mass += m.particles.mass(i);
  return std::sqrt(k_dz2 / mass);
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

WaveSpeedRun run_wave_bar(WaveBar& bar, double dt_safety, const WaveStepHook& after_step) {
  ParticleStore& p = bar.model.particles;
  const double a = bar.cell_m, zmin = bar.zmin_m, c_ref = bar.c_ref_m_s, tau = bar.pulse_s;
  std::vector<std::uint32_t> face;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    if (p.pz[i] < zmin + 0.25 * a) face.push_back(i);
  const double F0 = 1e-3;
  WaveSpeedRun run{.dt_s = dt_safety * bar.dt_crit_s};
  Simulation sim(bar.model, {.dt_s = run.dt_s, .fracture = false, .contacts = false});
  sim.add_load(std::make_unique<PointForces>(face, [tau, F0](double t, std::size_t) {
    const double s = t < tau ? std::sin(M_PI * t / tau) : 0.0;
    return Vec3{0, 0, F0 * s * s};
  }));
  const double zs[2] = {zmin + 40 * a, zmin + 80 * a};
  std::vector<std::uint32_t> station[2];
  for (int s = 0; s < 2; ++s)
    for (std::uint32_t i = 0; i < p.size(); ++i)
      if (std::abs(p.pz[i] - zs[s]) < 0.25 * a) station[s].push_back(i);
  double sum_tv[2] = {0, 0}, sum_v[2] = {0, 0};
  const double t_stop = (80 * a) / c_ref + tau + 10 * a / c_ref;
  const auto t0 = std::chrono::steady_clock::now();
  sim.start();
  while (sim.time_s() < t_stop) {
    sim.step();
    for (int s = 0; s < 2; ++s) {
      // Window each station to its incoming pulse, before the far-end reflection arrives.
      const double t_end = (zs[s] - zmin) / c_ref + tau + 10 * a / c_ref;
      if (sim.time_s() > t_end) continue;
      double v = 0;
      for (std::uint32_t i : station[s]) v += p.vz[i];
      v /= station[s].size();
      sum_tv[s] += sim.time_s() * v;
      sum_v[s] += v;
    }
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
    const double t1 = sum_tv[0] / sum_v[0], t2 = sum_tv[1] / sum_v[1];
    run.c_m_s = (zs[1] - zs[0]) / (t2 - t1);
  }
  return run;
}

}  // namespace brisance::verify
