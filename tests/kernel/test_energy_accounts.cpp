// The energy accounts close: what damping removes shows up as dissipated energy, and a load's
// work shows up as kinetic plus elastic energy.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/kernel/run_loop.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/loads/point_force.h"
#include "engine/verify/test_models.h"

namespace {

using namespace brisance;

double dt_crit(const Model& m) {
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  return stable_timestep(m, adj, 0.0).dt_crit_s;
}

TEST(EnergyAccounts, DampingDissipationClosesTheBalance) {
  Model m = verify::fcc_block(3, 3, 3, 1e-4, verify::reference_material());
  for (std::size_t i = 0; i < m.particles.size(); ++i)
    m.particles.vx[i] = 0.01 * std::sin(1e4 * m.particles.pz[i]);
  m.material.damping_per_s = 2e6;  // decays the motion within a few hundred steps
  Simulation sim(m, {.dt_s = 0.5 * dt_crit(m), .fracture = false, .contacts = false});
  sim.start();
  const double e0 = sim.energy().total_J();
  for (int s = 0; s < 3000; ++s) sim.step();
  const EnergyAccount e = sim.energy();
  EXPECT_GT(e.damping_dissipated_J, 0.9 * e0);  // most of the energy is gone ...
  EXPECT_LT(e.mechanical_J(), 0.1 * e0);
  EXPECT_LT(e.balance_error, 1e-3);             // ... and accounted for
}

TEST(EnergyAccounts, ExternalWorkBecomesMechanicalEnergy) {
  Model m = verify::chain(5, 1e-3, verify::reference_material());
  m.particles.inv_mass[0] = 0;
  m.particles.inv_inertia[0] = 0;
  Simulation sim(m, {.dt_s = 0.5 * dt_crit(m), .fracture = false, .contacts = false});
  sim.add_load(std::make_unique<PointForces>(std::vector<std::uint32_t>{4},
                                             [](double, std::size_t) { return Vec3{0.0, 1e-3, 0.0}; }));
  sim.start();
  for (int s = 0; s < 5000; ++s) sim.step();
  const EnergyAccount e = sim.energy();
  EXPECT_GT(e.external_work_J, 0);
  EXPECT_NEAR(e.mechanical_J(), e.external_work_J, 1e-3 * e.external_work_J);
}

TEST(EnergyAccounts, DivergenceIsCaughtNotGrownInto) {
  Model m = verify::fcc_block(2, 2, 2, 1e-4, verify::reference_material());
  for (std::size_t i = 0; i < m.particles.size(); ++i) m.particles.vx[i] = 1e-6 * ((i % 3) - 1.0);
  Simulation sim(m, {.dt_s = 1.5 * dt_crit(m), .fracture = false, .contacts = false});
  RunLoopSettings s;
  s.t_end_s = 5000 * sim.dt_s();
  s.check_every_steps = 10;
  const RunOutcome out = run_until(sim, s);
  EXPECT_NE(out.status, RunStatus::completed);
  EXPECT_NE(out.reason.find("instability"), std::string::npos) << out.reason;
}

}  // namespace

namespace {

// A beam snapping while its ends fly apart: it pushed during only the first half of the step
// in which it broke, so booking its energy at the break alone would create ½Δt·|F·v| (here
// a tenth of the energy). With the half-step correction the balance closes to O(Δt²).
TEST(EnergyAccounts, BeamBreakingInMotionClosesTheBalance) {
  for (const double v_m_s : {2.5, 3.5}) {  // the beam stops pairs slower than ≈ 1.7 m/s
    Model m = verify::two_particles({1, 0, 0}, 1e-4, verify::reference_material());
    m.particles.vx[0] = -0.5 * v_m_s;
    m.particles.vx[1] = 0.5 * v_m_s;
    // A small step, so that the beam breaks several steps into the stretch (at 0.5 Δt_crit it
    // snaps in the first step, where the correction makes its booked energy exactly zero).
    Simulation sim(m, {.dt_s = 0.05 * dt_crit(m), .fracture = true, .contacts = false});
    sim.start();
    const double e0 = sim.energy().total_J();
    for (int s = 0; s < 2000 && sim.broken_beams() == 0; ++s) sim.step();
    ASSERT_EQ(sim.broken_beams(), 1u) << "v = " << v_m_s;
    for (int s = 0; s < 10; ++s) sim.step();
    const EnergyAccount e = sim.energy();
    EXPECT_GT(e.broken_beams_J, 0.1 * e0) << "the beam held a real share of the energy";
    EXPECT_LT(e.balance_error, 0.01) << "v = " << v_m_s << ": broken " << e.broken_beams_J
                                     << " J of " << e0 << " J";
  }
}

}  // namespace

namespace {

// An inelastic head-on collision (restitution 0.5): the dashpot's work is booked from each
// half kick's impulse and the velocities either side of it, so kinetic energy lost equals
// dissipated energy to O(Δt²) — not to O(Δt) per collision, as a trapezoid of the power
// sampled at the half-step velocities gives.
TEST(EnergyAccounts, InelasticCollisionBooksItsDissipation) {
  Material mat = verify::reference_material();
  mat.restitution = 0.5;
  Model m = verify::two_particles({1, 0, 0}, 1e-4, mat);
  const double dt = 0.1 * dt_crit(m);
  m.beams.intact[0] = 0;  // two free spheres, 1 µm apart, closing at 1 m/s
  m.particles.px[1] += 1e-6;
  m.particles.vx[0] = 0.5;
  m.particles.vx[1] = -0.5;
  for (std::uint32_t i : {0u, 1u}) m.particles.tag[i] |= tag::lost_beam;
  Simulation sim(m, {.dt_s = dt, .fracture = true, .contacts = true});
  sim.start();
  const double e0 = sim.energy().total_J();
  for (int s = 0; s < 20000; ++s) sim.step();
  const EnergyAccount e = sim.energy();
  // They met and came apart at restitution × the approach speed.
  EXPECT_NEAR(m.particles.vx[1] - m.particles.vx[0], 0.5, 0.02);
  EXPECT_GT(e.contact_dissipated_J, 0.5 * e0);  // 1 − e² = 75 % in theory
  EXPECT_LT(e.balance_error, 2e-3);
}

// An account asked for ahead (request_energy_account: beam and contact energy from the step's
// own passes) and one computed by its own passes hold the same bits, step after step of a
// fracturing, colliding block.
void expect_accounts_asked_ahead_equal_their_own(double bond_damping_per_s) {
  auto block = [&] {
    Model m = verify::fcc_block(6, 6, 6, 1e-4, verify::reference_material());
    m.material.strain_threshold = 2e-4;
    m.material.bond_damping_per_s = bond_damping_per_s;
    for (std::size_t i = 0; i < m.particles.size(); ++i) {
      m.particles.vx[i] = 2.0 * std::sin(3e4 * m.particles.pz[i]);
      m.particles.vz[i] = -1.5 * std::cos(2e4 * m.particles.px[i]);
    }
    return m;
  };
  Model a = block(), b = block();
  const SimulationSettings set{.dt_s = 0.5 * dt_crit(a), .fracture = true, .contacts = true};
  Simulation ahead(a, set), own(b, set);
  ahead.start();
  own.start();
  std::size_t compared = 0;
  for (int s = 1; s <= 400; ++s) {
    const bool account = s % 7 == 0;
    if (account) ahead.request_energy_account();
    ahead.step();
    own.step();
    const nlohmann::json x = ahead.energy().to_json(), y = own.energy().to_json();
    EXPECT_EQ(x.dump(), y.dump()) << "step " << s << (account ? " (asked for ahead)" : "");
    compared += account;
  }
  EXPECT_GT(compared, 50u);
  EXPECT_GT(ahead.broken_beams(), 0u);
  EXPECT_GT(ahead.contacts().candidates(), 0u);
  EXPECT_GT(own.energy().contact_J, 0);
}

TEST(EnergyAccounts, AnAccountAskedForAheadHasTheBitsOfItsOwnPasses) {
  expect_accounts_asked_ahead_equal_their_own(0);
}
TEST(EnergyAccounts, AnAccountAskedForAheadHasTheBitsOfItsOwnPassesWithBondDamping) {
  expect_accounts_asked_ahead_equal_their_own(1e5);  // the damped pass's separate energy lanes
}

}  // namespace
