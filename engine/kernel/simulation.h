#pragma once
// The time stepper: kick–drift–kick leapfrog (velocity Verlet) for translation and rotation,
// with mass-proportional damping applied as an exact exponential decay in each half kick.
// One step: kick ½ + drift (one pass) → beam pass (forces, fracture, per-particle sums) →
// contacts → loads → kick ½. The Simulation borrows the Model; it owns the adjacency, contacts
// and energy accounts (no per-beam buffers).
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/kernel/beam_forces.h"
#include "engine/kernel/bond_damping.h"
#include "engine/kernel/contacts.h"
#include "engine/kernel/energy.h"
#include "engine/kernel/load.h"
#include "engine/model/model.h"

namespace brisance {

struct SimulationSettings {
  double dt_s = 0;
  bool fracture = true;
  bool contacts = true;
  double neighbor_skin_m = 0;    ///< Verlet skin (0: 0.2 d_min)
  int compact_every_steps = 1000;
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

  Simulation(Model& model, const SimulationSettings& settings);

  void add_load(std::unique_ptr<Load> load);
  /// Call after setting initial velocities and loads: evaluates forces at t = 0 and opens the
  /// energy accounts (the balance is measured against this state).
  void start();
  void step();

  double time_s() const { return time_s_; }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t broken_beams() const { return broken_total_; }
  double dt_s() const { return settings_.dt_s; }
  const Adjacency& adjacency() const { return adj_; }
  const Contacts& contacts() const { return contacts_; }
  Model& model() { return model_; }

  /// Energy accounts at the current step (walks all beams: not for every step).
  EnergyAccount energy();
  /// False if any position or velocity is not finite.
  bool state_finite() const;

 private:
  void compute_forces();
  KickLosses kick(double factor);  // second half kick; energy the dampings removed in it
  KickLosses kick_drift();  // first half kick and drift in one pass; the same losses
  void compact_beams();

  Model& model_;
  SimulationSettings settings_;
  Adjacency adj_;
  Contacts contacts_;
  std::vector<std::unique_ptr<Load>> loads_;
  double time_s_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t broken_total_ = 0;
  std::uint64_t broken_since_compact_ = 0;
  double damping_dissipated_J_ = 0;
  /// Bond damping loads of the last force evaluation (empty when the material has none).
  BondDampingSums bond_damping_;
  double bond_damping_dissipated_J_ = 0;
  double contact_dissipated_J_ = 0;
  double broken_energy_J_ = 0;
  double contact_onset_J_ = 0;
  /// The live contact loads' dissipated power at their evaluation and their
  /// Contacts::dissipative_load_rate.
  double contact_power_W_ = 0, contact_rate_ = 0;
  double initial_total_J_ = 0;
  double energy_scale_J_ = 0;
  bool started_ = false;
};

}  // namespace brisance
