// brisance's side of bench/peers.sh: the peers' problem (../shared/peers/common/lattice.py) in
// our engine. An FCC cube of 4·nc³ touching spheres, d = 1 mm, nc = round((N/4)^⅓), every
// touching pair joined by a beam; the particles in the central column at the top face
// (|x−xc|, |y−yc| ≤ L/6, z ≥ z_max − L/4) start at (0, 0, −V0), everything else at rest; no
// damping, no gravity, free faces; a fixed number of steps at our own stable step.
//   peer_punch N_TARGET STEPS [THREADS] [DT_SAFETY]
// Prints one key=value line in the peers' format (peer, n, bonds, steps, threads, wall_s,
// psteps_per_s first). wall_s is the stepping loop only; setup is reported as setup_s.
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "bench/host_load.h"
#include "engine/kernel/simulation.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/verify/test_models.h"

namespace {

using namespace brisance;
using Clock = std::chrono::steady_clock;

double cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: peer_punch N_TARGET STEPS [THREADS] [DT_SAFETY]\n";
    return 2;
  }
  const double n_target = std::atof(argv[1]);
  const long steps = std::atol(argv[2]);
  const int threads = argc > 3 ? std::atoi(argv[3]) : 1;
  const double safety = argc > 4 ? std::atof(argv[4]) : 0.5;  // brisance's default dt_safety
  const double v0 = std::getenv("BENCH_V0") ? std::atof(std::getenv("BENCH_V0")) : 5.0;
  const int nc = std::max(2, static_cast<int>(std::lround(std::cbrt(n_target / 4.0))));
  omp_set_num_threads(threads);
  const double load_start = bench::load1();
  const auto t_setup = Clock::now();

  // The peers' material where our model has the same knob: E, ρ, tensile failure strain
  // u_c/d = 2.54e-4, friction tan 30°, no weak beams, elastic contacts (restitution 1).
  Material mat = verify::reference_material();
  mat.E_Pa = 19.7e9;
  mat.density_kg_m3 = 2400;
  const double d_m = 1e-3, R_m = 0.5 * d_m, cohesion_Pa = 10e6;
  const double u_break_m = cohesion_Pa * R_m * R_m / (mat.E_Pa * R_m);  // peers: a / kn
  mat.strain_threshold = u_break_m / d_m;
  mat.weak_fraction = 0;
  mat.friction = std::tan(M_PI / 6);
  mat.restitution = 1.0;
  mat.damping_per_s = 0;
  // Fixed, not the default (0.05 since the crack-cube calibration): the README's peer ratios
  // were measured with k_b = 1, which breaks ~21 % of the beams in 200 steps of the punch.
  mat.bending_factor = 1.0;
  // The peers' cube has 2·nc half-cell layers per axis (sites at a·(i + {0, ½}), i < nc): a box
  // of side (nc − ½)·a + d holds exactly those sites with every sphere inside.
  const double side_mm = ((nc - 0.5) * std::sqrt(2.0) * d_m + d_m) * 1e3 * (1 + 1e-9);
  Model m = verify::fcc_box({side_mm, side_mm, side_mm}, d_m, mat);
  ParticleStore& p = m.particles;
  const verify::Bounds box = verify::centre_bounds(p);
  const Vec3 L = box.hi - box.lo;
  const double xc = 0.5 * (box.lo.x + box.hi.x), yc = 0.5 * (box.lo.y + box.hi.y), eps = 1e-9;
  std::size_t punched = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::abs(p.px[i] - xc) <= L.x / 6 + eps && std::abs(p.py[i] - yc) <= L.y / 6 + eps &&
        p.pz[i] >= box.hi.z - L.z / 4 - eps) {
      p.set_velocity(i, {0, 0, -v0});
      ++punched;
    }
  Adjacency adj;
  adj.build(p.size(), m.beams);
  const ContactParameters cp = ContactParameters::from(m.material, d_m);
  const StableTimestep st = stable_timestep(m, adj, cp.stiffness_N_m, cp.damping_ratio);
  const std::size_t bonds = m.beams.size();
  Simulation sim(m, {.dt_s = safety * st.dt_crit_s});
  sim.start();
  const double setup_s = std::chrono::duration<double>(Clock::now() - t_setup).count();

  const double cpu0 = cpu_s();
  const auto t0 = Clock::now();
  for (long s = 0; s < steps; ++s) sim.step();
  const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const double loop_cpu_s = cpu_s() - cpu0;
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const EnergyAccount e = sim.energy();
  std::printf(
      "peer=brisance n=%zu bonds=%zu steps=%ld threads=%d wall_s=%.3f psteps_per_s=%.0f "
      "loop_cpu_s=%.2f setup_s=%.2f dt=%.6g dt_rule=%g*dt_crit(Lanczos) sim_time_s=%.4g "
      "bonds_broken=%llu broken_pct=%.2f punched=%zu contact_candidates=%zu "
      "kinetic_end_J=%.4g balance_error=%.3g load1_start=%.2f load1_end=%.2f maxrss_mb=%.0f\n",
      p.size(), bonds, steps, threads, wall_s, p.size() * static_cast<double>(steps) / wall_s,
      loop_cpu_s, setup_s, sim.dt_s(), safety, sim.time_s(),
      static_cast<unsigned long long>(sim.broken_beams()),
      100.0 * static_cast<double>(sim.broken_beams()) / static_cast<double>(bonds), punched,
      sim.contacts().candidates(), e.kinetic_translational_J + e.kinetic_rotational_J,
      e.balance_error, load_start, bench::load1(), u.ru_maxrss / 1024.0);
  return sim.state_finite() ? 0 : 1;
}
