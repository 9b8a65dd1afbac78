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
#include <string>
#include <vector>

#include "bench/bench_support.h"
#include "bench/host_load.h"
#include "engine/kernel/simulation.h"
#include "engine/verify/wave_bar.h"

namespace {

using namespace brisance;
using Clock = std::chrono::steady_clock;

// The wave_speed verification problem (engine/verify/wave_bar.h), run at each dt_safety with
// energy-balance checks added after the steps.
struct WaveRow {
  double dt_safety, dt_s, dt_crit_s, wall_s, max_balance_error, final_balance_error, c, c_ref;
  std::size_t particles;
  std::uint64_t steps;
  std::string status;
};

WaveRow wave_run(double dt_safety) {
  verify::WaveBar bar = verify::wave_bar();
  WaveRow row{dt_safety, 0, bar.dt_crit_s, 0, 0, NAN, NAN, bar.c_ref_m_s, bar.model.particles.size(),
              0, "completed"};
  const double pulse_s = bar.pulse_s;
  const verify::WaveSpeedRun run = verify::run_wave_bar(bar, dt_safety, [&](Simulation& sim) {
    // The balance is checked every 10 steps, as a run would (run_loop checks every 50). Its
    // scale is the work put in so far, tiny while the pulse starts, so the error that is
    // charted is taken once the pulse has ended and all of its work is in.
    if (sim.steps() % 10 != 0) return true;
    if (!sim.state_finite()) {
      row.status = "non_finite";
      return false;
    }
    const double err = sim.energy().balance_error;
    if (sim.time_s() >= pulse_s) row.max_balance_error = std::max(row.max_balance_error, err);
    if (!(err <= 1.0)) {  // the run loop's default limit is 0.1; 1 = energy doubled: diverged
      row.max_balance_error = err;
      row.status = "diverged";
      return false;
    }
    return true;
  });
  row.dt_s = run.dt_s;
  row.wall_s = run.wall_s;
  row.steps = run.steps;
  if (!run.stopped) {
    row.final_balance_error = run.final_balance_error;
    row.max_balance_error = std::max(row.max_balance_error, row.final_balance_error);
    row.c = run.c_m_s;
  }
  return row;
}

int dt_sweep(const std::string& out, std::vector<double> safeties) {
  if (safeties.empty())
    safeties = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2};
  omp_set_num_threads(1);  // the bar is small; one thread keeps the wall times comparable
  std::ofstream f(out);
  f << "dt_safety,unsafe,dt_s,dt_crit_s,particles,steps,wall_s,particle_steps_per_s,status,"
       "max_balance_error_after_pulse,final_balance_error,wave_speed_m_s,wave_speed_ref_m_s,wave_speed_error,load1\n";
  for (double s : safeties) {
    const WaveRow r = wave_run(s);
    const double err = std::isfinite(r.c) ? std::abs(r.c / r.c_ref - 1) : NAN;
    char line[512];
    std::snprintf(line, sizeof line, "%g,%s,%.6e,%.6e,%zu,%llu,%.4f,%.4e,%s,%.4e,%.4e,%s,%.6g,%s,%.2f\n",
                  s, s > 1 ? "true" : "false", r.dt_s, r.dt_crit_s, r.particles,
                  static_cast<unsigned long long>(r.steps), r.wall_s,
                  r.particles * static_cast<double>(r.steps) / r.wall_s, r.status.c_str(),
                  r.max_balance_error, r.final_balance_error, std::isfinite(r.c) ? std::to_string(r.c).c_str() : "",
                  r.c_ref, std::isfinite(err) ? std::to_string(err).c_str() : "", bench::load1());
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
                      rate / rate1, bench::step_bytes_per_particle(m, sim.adjacency()), bench::load1());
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
