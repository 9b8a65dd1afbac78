#pragma once
// What a Simulation asks of the other ranks when a run is split over several processes (domain
// decomposition, engine/parallel, with MPI). A run on one process has none, and nothing here is
// called. Every call is collective: all ranks make it at the same point of the same step.
#include <optional>
#include <span>

#include "engine/common/exact_sum.h"
#include "engine/model/model.h"
#include "engine/model/renumbering.h"

namespace brisance {

class RankExchange {
 public:
  virtual ~RankExchange() = default;
  /// After the drift: brings the ghosts' positions, orientations and velocities up to date. When
  /// particles have moved so far that the halo may no longer hold every particle a beam or a
  /// contact of an owned one can reach, rebuilds the halo instead and returns how the local
  /// indices moved (the Simulation then renumbers what holds particle ids).
  virtual std::optional<ParticleRenumbering> refresh_ghosts(Model& m) = 0;
  /// After the beam pass: the ghosts take the tags their owners gave them in it, so a particle
  /// that lost a beam is a contact candidate on every rank from the same step on.
  virtual void refresh_ghost_tags(Model& m) = 0;
  /// Replaces each value by its sum over all ranks.
  virtual void sum(std::span<ExactSum> values) = 0;
  /// True on every rank when `local` is true on every rank.
  virtual bool all(bool local) = 0;
};

}  // namespace brisance
