#pragma once
// A Simulation's checkpoint state (SimulationState) between one rank's share and the whole
// run's, which is what a one-process run saves: a checkpoint of a split run is the one-process
// checkpoint, resumed on any number of ranks (collective where it says so).
//
// Whole → rank: counters and settings as they are; exact sums and the broken-beam count on
// rank 0 (zero elsewhere, so the ranks' sums are the whole); per-particle bond damping sums by
// global id; loads by their LoadStateMap. Rank → whole: the reverse, exact sums added as
// integers. Contact lists are not carried either way: the first step rebuilds them, and with
// partners summed in ascending id the forces do not depend on when a list was built.
#include <vector>

#include "engine/kernel/simulation.h"
#include "engine/parallel/halo.h"
#include "engine/parallel/load_states.h"
#include "engine/parallel/rank_exchange_mpi.h"

namespace brisance::parallel {

/// Collective: on rank 0 the whole run's state; elsewhere an empty one.
SimulationState gather_state(Comm& comm, MpiRankExchange& exchange, const Model& local,
                             const SimulationState& mine, const std::vector<LoadStateMap>& loads);

/// This rank's share of `whole` (every rank holds it).
SimulationState scatter_state(bool root, const Halo& halo, const Model& local, SimulationState whole,
                              const std::vector<LoadStateMap>& loads);

/// Contact lists that were never built (the next force evaluation builds them).
Contacts::ListState unbuilt_contact_lists();

}  // namespace brisance::parallel
