#pragma once
// A load's checkpoint state (Load::save_state) between one rank's part of the load and the
// layout the whole scene's load writes, so that a checkpoint of a run split over ranks is the
// one-process checkpoint and can be resumed on any number of ranks.
//
// The loads are not asked to know about ranks. What they write is logged field by field
// (StateField: scalars, vectors, exact sums), and which element of the whole load each element
// of a rank's vector is, is found once, when the scene is split: every vector of the whole
// load's state is filled with markers (element k holds k), the load is renumbered to the rank
// (the split's own renumbering, which keeps per-particle entries with their particles), and the
// markers read back. Bytes cannot hold large markers: a byte vector takes the map of a marked
// vector of the same lengths, the identity, or its rank's slice in rank order, whichever its
// markers (k mod 251 + 1) agree with; when none does (or a vector holds records that carry no
// marker), checkpoints of the run are refused, naming the load. Ownership of particles does not
// change during a run, so the maps hold to the end.
//
// Whole → rank: vectors by the map, scalars as they are, exact sums on rank 0 (zero elsewhere,
// so the ranks' sum is the whole). Rank → whole: vectors placed by the maps, scalars and
// replicated entries checked equal on every rank, exact sums added.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/kernel/load.h"
#include "engine/kernel/state_io.h"
#include "engine/parallel/comm.h"

namespace brisance::parallel {

class LoadStateMap {
 public:
  /// Collective. `load` is built on the whole scene; renumbers it with `to_local` onto `local`
  /// (as Load::renumber) and leaves it in the rank's share of the state it had.
  LoadStateMap(Comm& comm, Load& load, const ParticleRenumbering& to_local, const Model& local);

  /// Empty when the state maps; else why not (a field no marker can follow).
  const std::string& unmappable() const { return unmappable_; }
  /// This rank's share of `whole` (a whole-scene load's save_state bytes).
  std::string rank_share(const std::string& whole) const;
  /// Collective: on rank 0 the whole-scene layout of every rank's `share` (save_state bytes of
  /// the rank's load); elsewhere empty. Throws RunError when a value that every rank holds
  /// differs between ranks.
  std::string whole(Comm& comm, const std::string& share) const;

 private:
  std::string share_of(const std::string& whole) const;
  std::vector<StateField> fields_;  ///< the whole load's fields, in write order
  /// Per field: this rank's vector elements as indices into the whole vector (vectors only).
  std::vector<std::vector<std::uint64_t>> origin_;
  /// Rank 0: every rank's origin_, [rank][field].
  std::vector<std::vector<std::vector<std::uint64_t>>> rank_origin_;
  std::string unmappable_;
  bool root_ = true;
};

}  // namespace brisance::parallel
