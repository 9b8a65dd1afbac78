#pragma once
// The time stepper: kick–drift–kick leapfrog (velocity Verlet) for translation and rotation,
// with mass-proportional damping applied as an exact exponential decay in each half kick.
// One step: kick ½ + drift (one pass) → beam pass (forces, fracture, per-particle sums) →
// contacts → loads → kick ½. The Simulation borrows the Model; it owns the adjacency, contacts
// and energy accounts (no per-beam buffers). It steps the model's owned particles; when the run
// is split over ranks, a RankExchange keeps the ghosts current and adds up the accounts.
//
// The energy accounts are exact sums of per-block terms (ExactSum): the same bits for any thread
// count and any split of the blocks over ranks.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/kernel/beam_forces.h"
#include "engine/kernel/bond_damping.h"
#include "engine/kernel/contacts.h"
#include "engine/kernel/energy.h"
#include "engine/common/exact_sum.h"
#include "engine/kernel/load.h"
#include "engine/kernel/rank_exchange.h"
#include "engine/model/model.h"

namespace brisance {

struct SimulationSettings {
  double dt_s = 0;
  bool fracture = true;
  bool contacts = true;
  double neighbor_skin_m = 0;    ///< Verlet skin (0: 0.2 d_min)
  /// d_min of the contact stiffness k_n = factor · E · d_min (0: the model's smallest diameter).
  /// A rank's part of a split scene passes the whole scene's, so every rank uses the same k_n.
  double contact_d_min_m = 0;
  int compact_every_steps = 1000;
};

/// Smallest positive particle diameter, m (0 for a store without particles).
double min_diameter_m(const ParticleStore& p);

/// Everything a Simulation changes while it runs, besides the Model's particles and beams: a
/// checkpoint saves it, and restore() puts it back into a Simulation made like the original
/// (same model as built, settings and loads), so the run continues to the same bits. The
/// accounts stay exact sums (ExactSum), so a resumed run adds on to the same exact values.
struct SimulationState {
  double time_s = 0;
  std::uint64_t steps = 0;
  std::uint64_t broken_total = 0, broken_since_compact = 0;
  ExactSum damping_dissipated_J, bond_damping_dissipated_J, broken_energy_J, broken_power_W,
      contact_onset_J, contact_power_kicks_W, contact_rate_eighths, contact_power_W, contact_rate;
  double initial_total_J = 0, energy_scale_J = 0;
  bool started = false;
  BondDampingSums bond_damping;    ///< the last beam pass's damping loads (the next kick books them)
  Contacts::ListState contacts;
  std::vector<std::string> loads;  ///< each load's Load::save_state bytes, in add_load order
  /// f(field) for every field but the contacts and loads, in one fixed order (a checkpoint
  /// writes and reads them so).
  template <class Self, class F>
  static void fields(Self& s, F&& f) {
    f(s.time_s), f(s.steps), f(s.broken_total), f(s.broken_since_compact);
    f(s.damping_dissipated_J), f(s.bond_damping_dissipated_J), f(s.broken_energy_J), f(s.broken_power_W);
    f(s.contact_onset_J), f(s.contact_power_kicks_W), f(s.contact_rate_eighths), f(s.contact_power_W);
    f(s.contact_rate), f(s.initial_total_J), f(s.energy_scale_J), f(s.started);
    f(s.bond_damping.fx), f(s.bond_damping.fy), f(s.bond_damping.fz);
    f(s.bond_damping.tx), f(s.bond_damping.ty), f(s.bond_damping.tz);
  }
};

class Simulation {
 public:
  /// What the dampings removed in a half kick, J.
  struct KickLosses {
    double mass_damping_J = 0, bond_damping_J = 0;
    KickLosses& operator+=(const KickLosses& o) {
      mass_damping_J += o.mass_damping_J;
      bond_damping_J += o.bond_damping_J;
      return *this;
    }
  };

  /// The same, added exactly over the blocks (the same bits for any split of the blocks).
  struct KickSums {
    ExactSum mass_damping_J, bond_damping_J;
    KickSums& operator+=(const KickLosses& o) {
      mass_damping_J += o.mass_damping_J;
      bond_damping_J += o.bond_damping_J;
      return *this;
    }
  };

  Simulation(Model& model, const SimulationSettings& settings);

  void add_load(std::unique_ptr<Load> load);
  /// For a run split over ranks (borrowed; null, the default, for one process). Set before
  /// start(); the loads must already hold this rank's particles (Load::renumber).
  void set_exchange(RankExchange* exchange) { exchange_ = exchange; }
  /// Call after setting initial velocities and loads: evaluates forces at t = 0 and opens the
  /// energy accounts (the balance is measured against this state).
  void start();
  void step();
  /// The caller will ask for energy() right after the next step: its beam pass then sums the
  /// beams' elastic energy on the way, and energy() needs no pass of its own over the beams.
  void request_energy_account() { energy_requested_ = true; }

  double time_s() const { return time_s_; }
  std::uint64_t steps() const { return steps_; }
  /// Beams broken so far: on one process the current count, over ranks the count at the last
  /// energy() (run_until ends on one, so a finished run's count is current).
  std::uint64_t broken_beams() const { return exchange_ ? broken_total_all_ranks_ : broken_total_; }
  double dt_s() const { return settings_.dt_s; }
  const Adjacency& adjacency() const { return adj_; }
  const Contacts& contacts() const { return contacts_; }
  Model& model() { return model_; }

  /// Energy accounts at the current step (walks all beams: not for every step).
  EnergyAccount energy();
  /// False if any owned position or velocity is not finite (on any rank).
  bool state_finite() const;

  SimulationState state() const;
  /// Call on a Simulation constructed and given its loads as the saved one was, after the
  /// Model's particles and beams were restored (the adjacency is rebuilt from the beams).
  /// Throws InputError("checkpoint", ...) when the state does not fit (other load count).
  void restore(SimulationState s);

 private:
  void compute_forces();
  KickSums kick(double factor);  // second half kick; energy the dampings removed in it
  KickSums kick_drift();  // first half kick and drift in one pass; the same losses
  void compact_beams();
  /// The local layout changed (halo rebuilt): rebuilds what holds particle or beam ids.
  void renumber(const ParticleRenumbering& r);
  bool contacts_may_change(std::uint64_t newly_broken) const {
    return newly_broken > 0 || exchange_ != nullptr;  // a ghost's tag can change with no local break
  }
  /// f(state field, member) for every field of SimulationState::fields and the member it mirrors.
  template <class State, class Self, class F>
  static void pair_fields(State& s, Self& sim, F&& f);

  Model& model_;
  SimulationSettings settings_;
  Adjacency adj_;
  Contacts contacts_;
  std::vector<std::unique_ptr<Load>> loads_;
  RankExchange* exchange_ = nullptr;
  double time_s_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t broken_total_ = 0;
  std::uint64_t broken_since_compact_ = 0;
  std::uint64_t broken_total_all_ranks_ = 0;
  ExactSum damping_dissipated_J_;
  /// Bond damping loads of the last force evaluation (empty when the material has none).
  BondDampingSums bond_damping_;
  BeamPassScratch beam_scratch_;  // the beam pass's buffers, kept between steps
  ExactSum bond_damping_dissipated_J_;
  /// Broken beams: their elastic energy, and the power of their loads at the break (booked as
  /// ½Δt·P, see BeamPassStats::broken_power_W).
  ExactSum broken_energy_J_, broken_power_W_;
  ExactSum contact_onset_J_;
  /// Contact dissipation (Contacts::dissipative_load_rate): the sums, over both half kicks of
  /// every evaluation, of the contact power P (each pair counted from both sides, so 2P) and of
  /// the load rate Q in eighths (weights 1 and 3); the dissipated work is ¼Δt·that − Δt²/8·this.
  ExactSum contact_power_kicks_W_, contact_rate_eighths_;
  /// The live contact loads' power (2P) and load rate Q at their evaluation, this rank's share.
  ExactSum contact_power_W_, contact_rate_;
  double initial_total_J_ = 0;
  double energy_scale_J_ = 0;
  bool started_ = false;
  /// Nothing has moved since the last force passes (compute_forces), so the pair energies the
  /// contact pass met, and the beam energy the beam pass summed when it was asked to
  /// (request_energy_account), are the accounts: energy() after a step needs no pass of its own.
  bool forces_current_ = false;
  bool energy_requested_ = false, beam_energy_summed_ = false;
  ExactSum beam_energy_J_;
};

}  // namespace brisance
