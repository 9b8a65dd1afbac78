#pragma once
// A run shared by several processes (MPI ranks; engine/parallel implements this with Open MPI).
// run_job builds the scene, its loads and the time step on every rank exactly as for one process
// and hands them to split(); each rank then steps its own part and rank 0 gets the whole back
// for the analysis. Every call is collective (all ranks, same point of the run).
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "engine/kernel/load.h"
#include "engine/kernel/rank_exchange.h"
#include "engine/kernel/simulation.h"
#include "engine/model/model.h"

namespace brisance {

class RankPart {
 public:
  virtual ~RankPart() = default;
  /// This rank's particles (owned and ghosts) and the beams touching them.
  virtual Model& model() = 0;
  virtual RankExchange& exchange() = 0;
  /// Rank 0: the whole model in the global order; the other ranks an empty one.
  virtual Model gather() = 0;
  /// What the result records about the split (rank 0; the others get null): per-rank particles,
  /// beams and ghosts with their imbalance, halo width and rebuilds, traffic per step.
  virtual nlohmann::json summary() = 0;
  /// Checkpoints. Rank 0: the whole run's kernel state (the one-process layout) from every
  /// rank's `mine`; the others an empty one.
  virtual SimulationState gather_state(const SimulationState& mine) = 0;
  /// This rank's share of `whole` (the state a checkpoint holds, read on every rank).
  virtual SimulationState scatter_state(SimulationState whole) = 0;
  /// Empty when checkpoints can gather every load's state; else why not.
  virtual std::string checkpoint_refusal() const = 0;
};

class RankSplit {
 public:
  virtual ~RankSplit() = default;
  virtual int rank() const = 0;
  virtual int ranks() const = 0;
  /// Keeps this rank's part of `whole` (which is left empty) and renumbers `loads` to it.
  /// `skin_m` is the contact skin, `dt_s` the time step (they size the halo).
  virtual std::unique_ptr<RankPart> split(Model& whole, std::vector<std::unique_ptr<Load>>& loads,
                                          double skin_m, double dt_s) = 0;
  /// True on every rank when `local` is true on some rank.
  virtual bool any(bool local) = 0;
};

}  // namespace brisance
