#pragma once
// A rank's local particle store and its halo of ghosts (see docs/mpi.md).
//
// Local layout, in the global order throughout:
//   [0, pad)                       inert padding (never stepped, never a contact candidate)
//   [pad, owned_begin)             ghosts owned by lower ranks, ascending global id
//   [owned_begin, owned_end)       this rank's particles (owned_begin a multiple of the block)
//   [owned_end, size)              ghosts owned by higher ranks, ascending global id
// so "ascending local index" is "ascending global index" everywhere: beams stay sorted by their
// ends, contact partners sorted by id are in the global order, and the owned blocks are the
// global blocks. Ghosts of one owner sit side by side, so one message fills them.
//
// The halo holds every particle of another rank within `width_m` (centre to centre) of an owned
// particle when it is built, and every particle joined to an owned one by an intact beam. It is
// rebuilt when particles may have moved far enough to break that promise (RankExchange).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/model/model.h"
#include "engine/model/renumbering.h"
#include "engine/parallel/comm.h"
#include "engine/parallel/partition.h"

namespace brisance::parallel {

class Halo {
 public:
  static constexpr std::uint64_t kNone = UINT64_MAX;

  std::uint64_t global_begin = 0;  ///< this rank's first global particle
  std::size_t owned_begin = 0;     ///< its local index
  std::size_t owned_count = 0;
  std::size_t lower_count = 0;              ///< ghosts before the owned range
  std::vector<std::uint64_t> ghost_global;  ///< global ids of the ghosts, lower then upper

  /// Neighbour ranks (ascending), and per neighbour the owned particles sent to it (local
  /// indices, ascending) and the local range its ghosts fill.
  std::vector<int> peers;
  std::vector<std::vector<std::uint32_t>> send_local;
  std::vector<std::size_t> recv_begin, recv_count;
  /// Message buffers of the per-step exchanges, kept between steps.
  std::vector<std::vector<std::byte>> send_buffer, recv_buffer;

  std::size_t owned_end() const { return owned_begin + owned_count; }
  std::size_t pad() const { return owned_begin - lower_count; }
  std::size_t local_size() const { return owned_end() + ghost_global.size() - lower_count; }
  std::size_t ghosts() const { return ghost_global.size(); }
  /// Local index of global particle g, or kNone when this rank holds no copy of it.
  std::uint64_t local_of(std::uint64_t g) const;
  /// Global id of local entry k (kNone for padding).
  std::uint64_t global_of(std::size_t k) const;
  std::uint64_t sent_per_step() const;  ///< particles sent to all peers at every step
};

/// Per-particle bytes of the two per-step exchanges: the state a ghost needs (position,
/// orientation, velocity, angular velocity) and its tag.
inline constexpr std::size_t kStateDoubles = 13;
inline constexpr std::size_t kStepBytesPerGhost =
    kStateDoubles * sizeof(double) + sizeof(std::uint32_t);

/// The beams of a local store as global particle ids (what build_halo maps to local indices).
struct GlobalBeamEnds {
  std::vector<std::uint64_t> i, j;
};

/// Rebuilds the halo (collective: every rank calls it at the same point). `m` holds this rank's
/// particles laid out as `old` says (its ghosts are dropped or kept as the new halo needs) and
/// beams whose ends are `ends` in global ids (broken beams must have been removed: an intact
/// beam is held, intact, by both its ends' ranks). On return `m` is in the new layout, beams
/// mapped to local indices, m.owned set; returns the renumbering of `m`'s old entries.
ParticleRenumbering build_halo(Comm& comm, const Partition& part, Halo& halo, Model& m,
                               const GlobalBeamEnds& ends, double width_m);

/// The beam ends of `m` in global ids, through `halo`.
GlobalBeamEnds global_beam_ends(const Halo& halo, const BeamStore& b);

/// Sends the owned particles' positions, orientations and velocities to the ranks that hold
/// ghosts of them and fills this rank's ghosts (collective).
void refresh_ghost_state(Comm& comm, Halo& halo, ParticleStore& p);
/// The same for the tags (what the beam pass just changed: lost beams make contact candidates).
void refresh_ghost_tags(Comm& comm, Halo& halo, ParticleStore& p);

}  // namespace brisance::parallel
