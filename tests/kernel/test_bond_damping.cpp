// Bond damping: the dashpot loads keep momentum, leave rigid motions alone, only dissipate, are
// the same in the chunked pass and the scalar reference, are booked in the energy accounts, keep
// the bits for any thread count, and shorten the stable step as far as they must.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/api/run_job.h"
#include "engine/kernel/beam_forces.h"
#include "engine/kernel/bond_damping.h"
#include "engine/kernel/run_loop.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/verify/test_models.h"

namespace {

using namespace brisance;

constexpr double kGamma = 1e6;  // 1/µs

Model block_with_velocities(double gamma, std::uint64_t seed = 3) {
  Model m = verify::fcc_block(4, 4, 4, 1e-4, verify::reference_material());
  m.material.bond_damping_per_s = gamma;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  for (std::size_t i = 0; i < m.particles.size(); ++i) {
    m.particles.set_velocity(i, 1e-2 * Vec3{g(rng), g(rng), g(rng)});
    m.particles.set_angular_velocity(i, 1e2 * Vec3{g(rng), g(rng), g(rng)});
  }
  return m;
}

/// Per-particle damping loads alone: the pass with damping minus the pass without.
BondDampingSums damping_sums(Model m) {
  Adjacency adj;
  adj.build(m.particles.size(), m.beams, 64);
  BondDampingSums s;
  beam_pass(m, adj, false, 0.0, &s);
  return s;
}

TEST(BondDamping, KeepsMomentumAndOnlyDissipates) {
  const Model m = block_with_velocities(kGamma);
  const BondDampingSums s = damping_sums(m);
  const ParticleStore& p = m.particles;
  Vec3 force, angular;
  double power = 0, scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 f{s.fx[i], s.fy[i], s.fz[i]}, t{s.tx[i], s.ty[i], s.tz[i]};
    force += f;
    angular += cross(p.position(i), f) + t;
    power += dot(f, p.velocity(i)) + dot(t, p.angular_velocity(i));
    scale += norm(f);
  }
  ASSERT_GT(scale, 0);
  EXPECT_LT(norm(force), 1e-12 * scale);
  EXPECT_LT(norm(angular), 1e-12 * scale * 1e-3);  // lengths of order 1e-3 m
  EXPECT_LT(power, 0);
}

TEST(BondDamping, RigidMotionIsNotDamped) {
  Model m = verify::fcc_block(4, 4, 4, 1e-4, verify::reference_material());
  m.material.bond_damping_per_s = kGamma;
  const Vec3 v{0.3, -0.2, 0.1}, w{2e2, -1e2, 3e2};
  ParticleStore& p = m.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.set_velocity(i, v + cross(w, p.position(i)));
    p.set_angular_velocity(i, w);
  }
  const BondDampingSums s = damping_sums(m);
  // The same velocities with the raw relative velocity v_j − v_i would give |F| ~ γ μ |w| d.
  const double raw = kGamma * 0.5 / p.inv_mass[0] * norm(w) * 1e-4;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_LT(norm(Vec3{s.fx[i], s.fy[i], s.fz[i]}), 1e-9 * raw) << i;
    EXPECT_LT(norm(Vec3{s.tx[i], s.ty[i], s.tz[i]}), 1e-9 * raw * 1e-4) << i;
  }
}

TEST(BondDamping, ChunkedPassMatchesReferencePath) {
  for (const bool fracture : {false, true}) {
    Model a = block_with_velocities(kGamma);
    // Strain some beams past the threshold, so breaking lanes are mixed with damped ones.
    if (fracture)
      for (std::size_t i = 0; i < a.particles.size(); i += 7) a.particles.px[i] += 1e-7;
    Model b = a;
    Adjacency adj_a, adj_b;
    adj_a.build(a.particles.size(), a.beams, 64);
    adj_b.build(b.particles.size(), b.beams, 64);
    const BeamPassStats sa = beam_pass(a, adj_a, fracture);
    BeamResults r;
    const BeamPassStats sb = compute_beam_pass(b, r, fracture);
    gather_beam_loads(b, adj_b, r);
    if (fracture) {
      EXPECT_GT(sa.newly_broken, 0u);
    }
    EXPECT_EQ(sa.newly_broken, sb.newly_broken);
    double scale = 0;
    for (double x : b.particles.fx) scale = std::max(scale, std::abs(x));
    for (std::size_t i = 0; i < a.particles.size(); ++i) {
#if defined(__FMA__)
      EXPECT_NEAR(a.particles.fx[i], b.particles.fx[i], 1e-9 * scale);
      EXPECT_NEAR(a.particles.tz[i], b.particles.tz[i], 1e-9 * scale * 1e-4);
#else
      EXPECT_EQ(a.particles.fx[i], b.particles.fx[i]);
      EXPECT_EQ(a.particles.tz[i], b.particles.tz[i]);
#endif
    }
  }
}

TEST(BondDamping, DissipationClosesTheEnergyBalance) {
  Model m = block_with_velocities(kGamma);
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  const double dt = 0.5 * stable_timestep(m, adj, 0.0).dt_crit_s;
  Simulation sim(m, {.dt_s = dt, .fracture = false, .contacts = false});
  sim.start();
  const double e0 = sim.energy().total_J();
  for (int s = 0; s < 2000; ++s) sim.step();
  const EnergyAccount e = sim.energy();
  EXPECT_GT(e.bond_damping_dissipated_J, 0.5 * e0);
  EXPECT_EQ(e.damping_dissipated_J, 0.0);
  EXPECT_LT(e.balance_error, 1e-3) << "dissipated " << e.bond_damping_dissipated_J << " of " << e0;
}

TEST(BondDamping, StableStepAccountsForTheDamping) {
  // Strong damping (γ comparable to ω_max): the undamped limit 2/ω would blow up.
  Model base = block_with_velocities(0.0);
  Adjacency adj;
  adj.build(base.particles.size(), base.beams);
  const StableTimestep undamped = stable_timestep(base, adj, 0.0);
  Model strong = base;
  strong.material.bond_damping_per_s = undamped.omega_beams_rad_s;
  const StableTimestep damped = stable_timestep(strong, adj, 0.0);
  EXPECT_EQ(undamped.bond_damping_rate_per_s, 0.0);
  EXPECT_GT(damped.bond_damping_rate_per_s, strong.material.bond_damping_per_s);
  EXPECT_LT(damped.dt_crit_s, undamped.dt_crit_s);
  auto bounded = [&](double dt) {
    Model m = strong;
    Simulation sim(m, {.dt_s = dt, .fracture = false, .contacts = false});
    RunLoopSettings s;
    s.t_end_s = 3000 * dt;
    s.check_every_steps = 10;
    return run_until(sim, s).status == RunStatus::completed;
  };
  EXPECT_TRUE(bounded(0.95 * damped.dt_crit_s));
  EXPECT_FALSE(bounded(0.95 * undamped.dt_crit_s));
}

TEST(BondDamping, SameBitsForAnyThreadCount) {
  const nlohmann::json job = {
      {"name", "bond damping determinism"},
      {"seed", 5},
      {"scene", {{"kind", "box"}, {"size_mm", {1.2, 1.2, 1.2}}, {"particle_diameter_mm", 0.1},
                 {"packing", "random"}}},
      {"material", {{"bond_damping_per_us", 2.0}}},
      {"load", {{"kind", "expansion"}, {"strain_rate_per_s", 2000}}},
      {"run", {{"t_end_us", 3.0}}},
      {"analysis", {{"fit", "none"}}}};
  auto run = [&](int threads) {
    RunControl c;
    c.threads = threads;
    return run_job(job, c);
  };
  const nlohmann::json one = run(1), two = run(2);
  ASSERT_EQ(one["status"], "succeeded") << one.dump();
  EXPECT_GT(one["energy"]["bond_damping_dissipated_J"].get<double>(), 0);
  EXPECT_LT(one["energy"]["balance_error"].get<double>(), 1e-2);
  EXPECT_GT(one["broken_beams"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(one["state_hash"], two["state_hash"]);
  EXPECT_EQ(one["energy"].dump(), two["energy"].dump());
}

}  // namespace
