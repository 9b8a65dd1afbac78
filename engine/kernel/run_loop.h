#pragma once
// Advances a Simulation to an end time while watching it: NaN/inf in the state or an energy
// balance error above the limit stops the run with a reason (DESIGN §3.5: never a silent
// garbage result). Progress and cancellation are checked every `check_every_steps`.
#include <cstdint>
#include <functional>
#include <string>

#include "engine/kernel/simulation.h"

namespace brisance {

struct RunLoopSettings {
  double t_end_s = 0;
  double max_energy_error = 0.1;
  std::uint64_t check_every_steps = 50;
  /// Called at every check with the current energy account; return false to cancel.
  std::function<bool(const Simulation&, const EnergyAccount&)> on_check;
};

enum class RunStatus { completed, unstable, non_finite, cancelled };

struct RunOutcome {
  RunStatus status = RunStatus::completed;
  std::string reason;   ///< empty when completed
  EnergyAccount energy;  ///< at the last check
  double max_balance_error = 0;
};

RunOutcome run_until(Simulation& sim, const RunLoopSettings& s);
const char* to_string(RunStatus s);

}  // namespace brisance
