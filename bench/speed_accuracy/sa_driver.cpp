// Driver for the speed-vs-accuracy charts (bench/speed_accuracy/run_all.sh):
//   sa_driver dt_sweep OUT.csv [dt_safety ...]   time-step sweep on an elastic wave problem
//   sa_driver threads  OUT.csv [cells ...]       thread scaling 1 → max of a full step
// Every row carries the 1-minute load average read when it finished (the machine is shared).
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_support.h"
#include "engine/kernel/simulation.h"
#include "engine/loads/point_force.h"

namespace {

using namespace brisance;
using Clock = std::chrono::steady_clock;

double load1() {
  double l = 0;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = 0;
    std::fclose(f);
  }
  return l;
}

// The wave_speed verification geometry (engine/verify/verify_dynamics.cpp): a 4×4×120-cell FCC
// bar, d = 0.1 mm, w = d (isotropic springs, Poisson ratio 0), a sin² force pulse ≈ 30 cells
// long on the z = min face; the speed is the distance between two stations over the difference
// of the pulse-centroid arrival times. The analytic reference is c² = Σ k_b Δz_b² / Σ m.
struct WaveRow {
  double dt_safety, dt_s, dt_crit_s, wall_s, max_balance_error, final_balance_error, c, c_ref;
  std::size_t particles;
  std::uint64_t steps;
  std::string status;
};

WaveRow wave_run(double dt_safety, double dt_crit_s) {
  const double d = 1e-4;
  Model m = verify::fcc_block(4, 4, 120, d, verify::reference_material());
  ParticleStore& p = m.particles;
  double k_dz2 = 0, mass = 0;
  for (std::size_t b = 0; b < m.beams.size(); ++b) {
    const double dz = m.beams.rest_length[b] * m.beams.az[b];
    k_dz2 += beam_stiffness(m.section, m.beams.rest_length[b], m.beams.stiffness_factor[b]).axial *
             dz * dz;
  }
  for (std::size_t i = 0; i < p.size(); ++i) mass += p.mass(i);
  const double zmin = verify::centre_bounds(p).lo.z;
  const double c_ref = std::sqrt(k_dz2 / mass);
  const double a = d * std::sqrt(2.0);
  const double tau = 30 * a / c_ref;
  std::vector<std::uint32_t> face;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    if (p.pz[i] < zmin + 0.25 * a) face.push_back(i);
  const double F0 = 1e-3;
  WaveRow row{dt_safety, dt_safety * dt_crit_s, dt_crit_s, 0, 0, NAN, NAN, c_ref, p.size(), 0,
              "completed"};
  Simulation sim(m, {.dt_s = row.dt_s, .fracture = false, .contacts = false});
  sim.add_load(std::make_unique<PointForces>(face, [&](double t, std::size_t) {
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
  const auto t0 = Clock::now();
  sim.start();
  while (sim.time_s() < t_stop) {
    sim.step();
    for (int s = 0; s < 2; ++s) {
      const double t_end = (zs[s] - zmin) / c_ref + tau + 10 * a / c_ref;
      if (sim.time_s() > t_end) continue;
      double v = 0;
      for (std::uint32_t i : station[s]) v += p.vz[i];
      v /= station[s].size();
      sum_tv[s] += sim.time_s() * v;
      sum_v[s] += v;
    }
    // The balance is checked every 10 steps, as a run would (run_loop checks every 50). Its
    // scale is the work put in so far, tiny while the pulse starts, so the error that is
    // charted is taken once the pulse has ended and all of its work is in.
    if (sim.steps() % 10 == 0) {
      if (!sim.state_finite()) {
        row.status = "non_finite";
        break;
      }
      const double err = sim.energy().balance_error;
      if (sim.time_s() >= tau) row.max_balance_error = std::max(row.max_balance_error, err);
      if (!(err <= 1.0)) {  // the run loop's default limit is 0.1; 1 = energy doubled: diverged
        row.max_balance_error = err;
        row.status = "diverged";
        break;
      }
    }
  }
  row.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  row.steps = sim.steps();
  if (row.status == "completed") {
    row.final_balance_error = sim.energy().balance_error;
    row.max_balance_error = std::max(row.max_balance_error, row.final_balance_error);
    const double t1 = sum_tv[0] / sum_v[0], t2 = sum_tv[1] / sum_v[1];
    row.c = (zs[1] - zs[0]) / (t2 - t1);
  }
  return row;
}

int dt_sweep(const std::string& out, std::vector<double> safeties) {
  if (safeties.empty())
    safeties = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2};
  omp_set_num_threads(1);  // the bar is small; one thread keeps the wall times comparable
  Model m = verify::fcc_block(4, 4, 120, 1e-4, verify::reference_material());
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  const double dt_crit = stable_timestep(m, adj, 0.0).dt_crit_s;  // as the verification case
  std::ofstream f(out);
  f << "dt_safety,unsafe,dt_s,dt_crit_s,particles,steps,wall_s,particle_steps_per_s,status,"
       "max_balance_error_after_pulse,final_balance_error,wave_speed_m_s,wave_speed_ref_m_s,wave_speed_error,load1\n";
  for (double s : safeties) {
    const WaveRow r = wave_run(s, dt_crit);
    const double err = std::isfinite(r.c) ? std::abs(r.c / r.c_ref - 1) : NAN;
    char line[512];
    std::snprintf(line, sizeof line, "%g,%s,%.6e,%.6e,%zu,%llu,%.4f,%.4e,%s,%.4e,%.4e,%s,%.6g,%s,%.2f\n",
                  s, s > 1 ? "true" : "false", r.dt_s, r.dt_crit_s, r.particles,
                  static_cast<unsigned long long>(r.steps), r.wall_s,
                  r.particles * static_cast<double>(r.steps) / r.wall_s, r.status.c_str(),
                  r.max_balance_error, r.final_balance_error, std::isfinite(r.c) ? std::to_string(r.c).c_str() : "",
                  r.c_ref, std::isfinite(err) ? std::to_string(err).c_str() : "", load1());
    f << line << std::flush;
    std::cout << line << std::flush;
  }
  return 0;
}

// Full steps on the intact and the 30 %-broken lattice, 1 → max threads, each timed over enough
// steps for ≥ 2 s, after 5 warm-up steps.
int threads_sweep(const std::string& out, std::vector<int> cells) {
  if (cells.empty()) cells = {29, 63};
  const int max_threads = omp_get_max_threads();
  std::ofstream f(out);
  f << "case,cells,particles,threads,steps,wall_s,particle_steps_per_s,speedup,"
       "bytes_per_particle,load1\n";
  for (int c : cells)
    for (const char* kind : {"intact", "broken30"}) {
      const Model base = std::string(kind) == "intact" ? bench::intact_fcc(c) : bench::broken_fcc(c);
      const double dt = bench::safe_dt_s(base);
      double rate1 = 0;
      for (int t = 1; t <= max_threads; ++t) {
        omp_set_num_threads(t);
        Model m = base;
        Simulation sim(m, {.dt_s = dt});
        sim.start();
        for (int s = 0; s < 5; ++s) sim.step();
        std::uint64_t steps = 0;
        const auto t0 = Clock::now();
        double wall = 0;
        while (wall < 2.0 || steps < 3) {
          sim.step();
          ++steps;
          wall = std::chrono::duration<double>(Clock::now() - t0).count();
        }
        const double rate = m.particles.size() * static_cast<double>(steps) / wall;
        if (t == 1) rate1 = rate;
        char line[512];
        std::snprintf(line, sizeof line, "%s,%d,%zu,%d,%llu,%.4f,%.4e,%.3f,%.1f,%.2f\n", kind, c,
                      m.particles.size(), t, static_cast<unsigned long long>(steps), wall, rate,
                      rate / rate1, bench::step_bytes_per_particle(m, sim.adjacency()), load1());
        f << line << std::flush;
        std::cout << line << std::flush;
      }
    }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string usage =
      "usage: sa_driver dt_sweep OUT.csv [dt_safety ...] | sa_driver threads OUT.csv [cells ...]\n";
  if (argc < 3) {
    std::cerr << usage;
    return 2;
  }
  const std::string mode = argv[1], out = argv[2];
  if (mode == "dt_sweep") {
    std::vector<double> v;
    for (int k = 3; k < argc; ++k) v.push_back(std::stod(argv[k]));
    return dt_sweep(out, v);
  }
  if (mode == "threads") {
    std::vector<int> v;
    for (int k = 3; k < argc; ++k) v.push_back(std::stoi(argv[k]));
    return threads_sweep(out, v);
  }
  std::cerr << usage;
  return 2;
}
