#pragma once
// A whole scene into one rank's part, and the ranks' parts back into the whole (collective).
//
// Today every rank builds the whole scene (deterministic: the same job and seed give the same
// bits on every rank), keeps its part and drops the rest, so the peak memory of a rank is one
// whole scene while it starts and O(N/R + halo) while it runs. The path at scale is the build by
// slabs described in docs/mpi.md.
#include <memory>

#include "engine/model/model.h"
#include "engine/model/renumbering.h"
#include "engine/parallel/comm.h"
#include "engine/parallel/rank_exchange_mpi.h"

namespace brisance::parallel {

struct RankModel {
  Model model;  ///< owned particles, ghosts and the beams touching the owned ones
  std::unique_ptr<MpiRankExchange> exchange;
  /// Global particle id → local index for the owned particles (others dropped): for the loads
  /// built on the whole scene (Load::renumber).
  ParticleRenumbering global_to_local;
};

/// This rank's part of `whole` (identical on every rank), its halo built.
RankModel decompose(Comm& comm, const Model& whole, const HaloSettings& settings);

/// On rank 0: the whole model in the global order (every rank's owned particles, and the beams
/// each owns, i.e. whose i end it owns); on the others an empty Model.
/// `bytes` (rank 0): what the gather moved, rank 0's own part included.
Model gather_model(Comm& comm, const Model& local, const Halo& halo, std::uint64_t* bytes = nullptr);

}  // namespace brisance::parallel
