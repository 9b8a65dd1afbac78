#pragma once
// Advances a Simulation to an end time while watching it: NaN/inf in the state or an energy
// balance error above the limit stops the run with a reason (DESIGN §3.5: never a silent
// garbage result). Progress and cancellation are checked every `check_every_steps`; what must
// happen at an exact step (snapshots, history, checkpoints) is asked after every step.
#include <cstdint>
#include <functional>
#include <string>

#include "engine/kernel/simulation.h"
#include "engine/kernel/step_schedule.h"

namespace brisance {

struct RunOutcome;

struct RunLoopSettings {
  double t_end_s = 0;
  double max_energy_error = 0.1;
  std::uint64_t check_every_steps = 50;
  /// Called at every check with the current energy account; return false to cancel.
  std::function<bool(const Simulation&, const EnergyAccount&)> on_check;
  /// Called once at the start and after every step (after that step's check, so `so_far`
  /// holds what a checkpoint must carry): snapshots, history rows and checkpoints at their
  /// exact steps. Keep it cheap when it has nothing to do. Return false to stop the run as
  /// interrupted (a checkpoint was written).
  std::function<bool(Simulation&, const RunOutcome& so_far)> at_step;
  /// Whether at_step will ask for an energy account after step n (history rows): the step's
  /// beam pass then sums the beams' energy on the way (Simulation::request_energy_account).
  /// Only a saving: an account asked for without it is computed all the same.
  std::function<bool(std::uint64_t n)> energy_wanted_at;
};

enum class RunStatus { completed, unstable, non_finite, cancelled, interrupted };

struct RunOutcome {
  RunStatus status = RunStatus::completed;
  std::string reason;   ///< empty when completed
  EnergyAccount energy;  ///< at the last check
  double max_balance_error = 0;
};

/// `resumed`: the outcome saved with a checkpoint of `sim` (restored to that step); the run
/// continues without a second start or check of that step.
RunOutcome run_until(Simulation& sim, const RunLoopSettings& s,
                     const RunOutcome* resumed = nullptr);

const char* to_string(RunStatus s);

}  // namespace brisance
