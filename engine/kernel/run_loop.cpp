#include "engine/kernel/run_loop.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace brisance {

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::completed: return "completed";
    case RunStatus::unstable: return "unstable";
    case RunStatus::non_finite: return "non_finite";
    case RunStatus::cancelled: return "cancelled";
    case RunStatus::interrupted: return "interrupted";
  }
  return "?";
}

RunOutcome run_until(Simulation& sim, const RunLoopSettings& s, const RunOutcome* resumed) {
  RunOutcome out = resumed ? *resumed : RunOutcome{};
  const std::uint64_t total = step_at(s.t_end_s, sim.dt_s());
  const std::uint64_t every = std::max<std::uint64_t>(1, s.check_every_steps);
  auto check = [&]() -> bool {
    if (!sim.state_finite()) {
      out.status = RunStatus::non_finite;
      std::ostringstream m;
      m << "instability: non-finite position or velocity at step " << sim.steps() << " (t = "
        << sim.time_s() * 1e6 << " us); the time step is too large or the load is singular";
      out.reason = m.str();
      return false;
    }
    out.energy = sim.energy();
    out.max_balance_error = std::max(out.max_balance_error, out.energy.balance_error);
    if (!(out.energy.balance_error <= s.max_energy_error)) {
      out.status = RunStatus::unstable;
      std::ostringstream m;
      m << "instability: energy balance error " << out.energy.balance_error
        << " exceeds run.max_energy_error = " << s.max_energy_error << " at step " << sim.steps()
        << " (t = " << sim.time_s() * 1e6 << " us)";
      out.reason = m.str();
      return false;
    }
    if (s.on_check && !s.on_check(sim, out.energy)) {
      out.status = RunStatus::cancelled;
      out.reason = "cancelled";
      return false;
    }
    return true;
  };
  auto hook = [&]() -> bool {
    if (!s.at_step || s.at_step(sim, out)) return true;
    out.status = RunStatus::interrupted;
    out.reason = "interrupted at step " + std::to_string(sim.steps()) + " (a checkpoint was written)";
    return false;
  };
  if (!resumed) {
    if (sim.steps() == 0) sim.start();
    if (!check() || !hook()) return out;
  }
  auto checked = [&](std::uint64_t n) { return n % every == 0 || n == total; };
  while (sim.steps() < total) {
    const std::uint64_t next = sim.steps() + 1;
    if (checked(next) || (s.energy_wanted_at && s.energy_wanted_at(next))) sim.request_energy_account();
    sim.step();
    if (checked(sim.steps()) && !check()) return out;
    if (!hook()) return out;
  }
  return out;
}

}  // namespace brisance
