#pragma once
// The kernel's RankExchange over MPI: ghost refreshes through the halo, rebuilding it when the
// particles may have moved out of its promise, exact sums through an integer reduction.
#include <cstdint>

#include "engine/kernel/rank_exchange.h"
#include "engine/parallel/comm.h"
#include "engine/parallel/halo.h"
#include "engine/parallel/partition.h"

namespace brisance::parallel {

/// How wide the halo is and when it is rebuilt. A contact partner of an owned particle is at
/// most 2 r_max + skin away when a neighbour list is built; the halo is `margin_m` wider, and it
/// is rebuilt before any particle can have moved half the margin since it was built (the
/// displacement bound is Σ max|v|·Δt over the steps). Beam partners are in it by topology.
struct HaloSettings {
  double width_m = 0;
  double margin_m = 0;
  double dt_s = 0;
  static HaloSettings for_model(const Model& global, double skin_m, double dt_s);
};

class MpiRankExchange : public RankExchange {
 public:
  MpiRankExchange(Comm& comm, Partition part, Halo halo, const HaloSettings& s)
      : comm_(comm), part_(std::move(part)), halo_(std::move(halo)), settings_(s) {}

  std::optional<ParticleRenumbering> refresh_ghosts(Model& m) override;
  void refresh_ghost_tags(Model& m) override;
  void sum(std::span<ExactSum> values) override;
  bool all(bool local) override { return comm_.all(local); }

  const Halo& halo() const { return halo_; }
  const Partition& partition() const { return part_; }
  const HaloSettings& settings() const { return settings_; }
  std::uint64_t halo_rebuilds() const { return rebuilds_; }
  std::uint64_t steps() const { return steps_; }  ///< refresh_ghosts calls
  /// Ghost state and tag messages of the steps so far (not the rebuilds), for the benchmarks.
  std::uint64_t step_messages() const { return step_messages_; }
  std::uint64_t step_bytes() const { return step_bytes_; }
  double halo_s() const { return halo_s_; }  ///< wall time in ghost refreshes and rebuilds

 private:
  Comm& comm_;
  Partition part_;
  Halo halo_;
  HaloSettings settings_;
  double moved_bound_m_ = 0;
  std::uint64_t rebuilds_ = 0, steps_ = 0, step_messages_ = 0, step_bytes_ = 0;
  double halo_s_ = 0;
};

}  // namespace brisance::parallel
