// Driver for the speed-vs-accuracy charts (bench/speed_accuracy/run_all.sh):
//   sa_driver dt_sweep OUT.csv [dt_safety ...]   time-step sweep on an elastic wave problem
//   sa_driver threads  OUT.csv [cells ...]       thread scaling 1 → max of a full step
//   sa_driver crushed  OUT.csv [dt_safety ...]   stability of crushed, confined contact clusters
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
#include "engine/kernel/stable_timestep.h"
#include "engine/scene/scene_builder.h"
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

// The stiffest contact modes a run can meet: a crushed zone, where every particle has lost its
// beams and presses on all its neighbours. FCC (twelve contacts each, the densest packing of
// equal spheres) or a random packing, every beam broken, squeezed by 0.1 % so every neighbour
// overlaps, the outer layer clamped so the cluster stays compressed, random velocities; run at
// dt = dt_safety × dt_crit (the job's dt_crit: contact mode and beams; the crushed zone's limit
// 2/omega_crushed_zone beside it as dt_over_crushed_zone_limit) for 3000 steps, with the
// default contact dashpot (restitution 0.5), a stronger one (0.1), none (1), and with friction. An unstable mode shows as
// energy growth: "diverged" when the balance error passes 1.
Model crushed(bool fcc, double restitution, double friction) {
  Material mat;
  mat.restitution = restitution;
  mat.friction = friction;
  const nlohmann::json scene = {{"kind", "box"},
                                {"size_mm", {1.0, 1.0, 1.0}},
                                {"particle_diameter_mm", 0.1},
                                {"particle_diameter_2_mm", 0.0},
                                {"fraction_2", 0.0},
                                {"packing", fcc ? "fcc" : "random"},
                                {"bond_tolerance", 0.1},
                                {"beam_width_factor", 0.6},
                                {"diameter_mm", 140.0},
                                {"length_mm", 280.0},
                                {"hole_diameter_mm", 0.0}};
  Model m = build_scene(scene, mat, 3);
  ParticleStore& p = m.particles;
  for (auto& flag : m.beams.intact) flag = 0;
  m.beams.compact();
  double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double c[3] = {p.px[i], p.py[i], p.pz[i]};
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], c[a]), hi[a] = std::max(hi[a], c[a]);
  }
  const double centre[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < p.size(); ++i) {
    double* c[3] = {&p.px[i], &p.py[i], &p.pz[i]};
    bool outer = false;
    for (int a = 0; a < 3; ++a) {
      outer = outer || *c[a] - lo[a] < 1e-4 || hi[a] - *c[a] < 1e-4;
      *c[a] = centre[a] + (1 - 1e-3) * (*c[a] - centre[a]);
    }
    p.tag[i] |= tag::lost_beam;
    if (outer) {
      p.inv_mass[i] = p.inv_inertia[i] = 0;
      p.tag[i] |= tag::fixed;
    } else {
      p.vx[i] = 0.1 * u(rng); p.vy[i] = 0.1 * u(rng); p.vz[i] = 0.1 * u(rng);
    }
  }
  return m;
}

int crushed_sweep(const std::string& out, std::vector<double> safeties) {
  if (safeties.empty()) safeties = {0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 1.0, 1.05, 1.1};
  std::ofstream f(out);
  f << "cluster,restitution,friction,particles,dt_safety,dt_s,dt_crit_s,omega_contact_rad_s,"
       "omega_crushed_zone_rad_s,dt_over_crushed_zone_limit,omega_beams_rad_s,steps,status,max_balance_error,load1\n";
  struct Case {
    bool fcc;
    double restitution, friction;
  };
  for (const Case c : {Case{true, 0.5, 0}, Case{true, 0.1, 0}, Case{true, 1.0, 0},
                       Case{true, 0.5, 0.5}, Case{false, 0.5, 0}, Case{false, 1.0, 0}}) {
    {
      const bool fcc = c.fcc;
      const double e = c.restitution;
      const Model base = crushed(fcc, e, c.friction);
      Adjacency adj;
      adj.build(base.particles.size(), base.beams);
      const ContactParameters cp = ContactParameters::from(base.material, 1e-4);
      const StableTimestep st = stable_timestep(base, adj, cp.stiffness_N_m, cp.damping_ratio);
      for (double s : safeties) {
        Model m = base;
        Simulation sim(m, {.dt_s = s * st.dt_crit_s});
        sim.start();
        std::string status = "completed";
        double worst = 0;
        std::uint64_t steps = 0;
        for (; steps < 3000; ++steps) {
          sim.step();
          if (steps % 50 != 49) continue;
          if (!sim.state_finite()) {
            status = "non_finite";
            break;
          }
          worst = std::max(worst, sim.energy().balance_error);
          if (!(worst <= 1.0)) {
            status = "diverged";
            break;
          }
        }
        char line[512];
        std::snprintf(line, sizeof line, "%s,%g,%g,%zu,%g,%.6e,%.6e,%.6e,%.6e,%.4f,%.6e,%llu,%s,%.4e,%.2f\n",
                      fcc ? "fcc" : "random", e, c.friction, m.particles.size(), s, s * st.dt_crit_s,
                      st.dt_crit_s, st.omega_contact_rad_s, st.omega_crushed_zone_rad_s,
                      s * st.dt_crit_s * st.omega_crushed_zone_rad_s / 2.0, st.omega_beams_rad_s,
                      static_cast<unsigned long long>(steps), status.c_str(), worst, bench::load1());
        f << line << std::flush;
        std::cout << line << std::flush;
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string usage =
      "usage: sa_driver dt_sweep OUT.csv [dt_safety ...] | sa_driver threads OUT.csv [cells ...]"
      " | sa_driver crushed OUT.csv [dt_safety ...]\n";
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
  if (mode == "crushed") {
    std::vector<double> v;
    for (int k = 3; k < argc; ++k) v.push_back(std::stod(argv[k]));
    return crushed_sweep(out, v);
  }
  if (mode == "threads") {
    std::vector<int> v;
    for (int k = 3; k < argc; ++k) v.push_back(std::stoi(argv[k]));
    return threads_sweep(out, v);
  }
  std::cerr << usage;
  return 2;
}
