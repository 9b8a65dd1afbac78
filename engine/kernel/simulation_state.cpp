// Simulation::state and restore: the step counters, energy accounts, contact lists and loads a
// checkpoint carries (engine/io/checkpoint.h writes them to a file).
#include "engine/kernel/simulation.h"

#include "engine/common/error.h"

namespace brisance {

template <class State, class Self, class F>
void Simulation::pair_fields(State& s, Self& sim, F&& f) {
  f(s.time_s, sim.time_s_), f(s.steps, sim.steps_), f(s.broken_total, sim.broken_total_);
  f(s.broken_since_compact, sim.broken_since_compact_);
  f(s.damping_dissipated_J, sim.damping_dissipated_J_);
  f(s.bond_damping_dissipated_J, sim.bond_damping_dissipated_J_);
  f(s.broken_energy_J, sim.broken_energy_J_), f(s.broken_power_W, sim.broken_power_W_);
  f(s.contact_onset_J, sim.contact_onset_J_);
  f(s.contact_power_kicks_W, sim.contact_power_kicks_W_), f(s.contact_rate_eighths, sim.contact_rate_eighths_);
  f(s.contact_power_W, sim.contact_power_W_), f(s.contact_rate, sim.contact_rate_);
  f(s.initial_total_J, sim.initial_total_J_), f(s.energy_scale_J, sim.energy_scale_J_);
  f(s.started, sim.started_), f(s.bond_damping, sim.bond_damping_);
}

SimulationState Simulation::state() const {
  // Over ranks this is the rank's share (its exact sums, its particles' loads); RankPart
  // gathers the shares into the one-process state a checkpoint holds.
  SimulationState s;
  pair_fields(s, *this, [](auto& to, const auto& from) { to = from; });
  s.contacts = contacts_.list_state();
  for (const auto& l : loads_) {
    std::string bytes;
    StateWriter w(bytes);
    l->save_state(w);
    s.loads.push_back(std::move(bytes));
  }
  return s;
}

void Simulation::restore(SimulationState s) {
  if (s.loads.size() != loads_.size())
    throw InputError("checkpoint", "the checkpoint holds " + std::to_string(s.loads.size()) +
                                       " loads, the job makes " + std::to_string(loads_.size()));
  for (std::size_t k = 0; k < loads_.size(); ++k) {
    StateReader r(s.loads[k]);
    loads_[k]->restore_state(r);
    r.expect_end();
  }
  contacts_.restore_list_state(std::move(s.contacts));
  forces_current_ = false;
  adj_.build(model_.particles.size(), model_.beams);
  pair_fields(s, *this, [](const auto& from, auto& to) { to = from; });
  // Over ranks: rank 0 holds the whole count until the next energy account sums the shares.
  broken_total_all_ranks_ = broken_total_;
}

}  // namespace brisance
