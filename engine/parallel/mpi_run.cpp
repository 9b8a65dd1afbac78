#include "engine/parallel/mpi_run.h"

#include <chrono>
#include <cstring>

#include "engine/parallel/decompose.h"
#include "engine/parallel/load_states.h"
#include "engine/parallel/rank_state.h"

namespace brisance::parallel {

namespace {

/// What each rank reports for the result's decomposition summary.
struct RankReport {
  std::uint64_t particles, beams, ghosts, halo_rebuilds, steps, step_messages, step_bytes;
  double halo_s, wait_s, run_s;
};

class MpiRankPart : public RankPart {
 public:
  MpiRankPart(Comm& comm, RankModel part)
      : comm_(comm),
        part_(std::move(part)),
        t0_(std::chrono::steady_clock::now()),
        wait0_(comm.stats().wait_s) {}
  Model& model() override { return part_.model; }
  RankExchange& exchange() override { return *part_.exchange; }
  Model gather() override {
    const auto t0 = std::chrono::steady_clock::now();
    Model whole = gather_model(comm_, part_.model, part_.exchange->halo(), &gather_bytes_);
    gather_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return whole;
  }
  nlohmann::json summary() override;
  SimulationState gather_state(const SimulationState& mine) override {
    return parallel::gather_state(comm_, *part_.exchange, part_.model, mine, loads_);
  }
  SimulationState scatter_state(SimulationState whole) override {
    return parallel::scatter_state(comm_.rank() == 0, part_.exchange->halo(), part_.model, std::move(whole),
                                   loads_);
  }
  std::string checkpoint_refusal() const override {
    for (std::size_t k = 0; k < loads_.size(); ++k)
      if (!loads_[k].unmappable().empty())
        return "load " + std::to_string(k + 1) + " of " + std::to_string(loads_.size()) + ": " +
               loads_[k].unmappable();
    return {};
  }
  /// Splits each load (built on the whole scene) to this rank, keeping the map of its state.
  void split_loads(std::vector<std::unique_ptr<Load>>& loads, const ParticleRenumbering& to_local) {
    for (auto& l : loads) loads_.emplace_back(comm_, *l, to_local, part_.model);
  }

 private:
  Comm& comm_;
  RankModel part_;
  std::vector<LoadStateMap> loads_;
  std::uint64_t gather_bytes_ = 0;  // the last gather's (rank 0)
  double gather_s_ = 0;
  std::chrono::steady_clock::time_point t0_;
  double wait0_;
};

nlohmann::json MpiRankPart::summary() {
  const MpiRankExchange& x = *part_.exchange;
  const Model& m = part_.model;
  RankReport mine{};
  mine.particles = x.halo().owned_count;
  for (std::size_t k = 0; k < m.beams.size(); ++k) mine.beams += m.owns(m.beams.i[k]) ? 1 : 0;
  mine.ghosts = x.halo().ghosts();
  mine.halo_rebuilds = x.halo_rebuilds();
  mine.steps = x.steps();
  mine.step_messages = x.step_messages();
  mine.step_bytes = x.step_bytes();
  mine.halo_s = x.halo_s();
  mine.wait_s = comm_.stats().wait_s - wait0_;
  mine.run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  std::vector<std::byte> bytes(sizeof mine);
  std::memcpy(bytes.data(), &mine, sizeof mine);
  const std::vector<std::byte> all = comm_.gather_to_root(bytes);
  if (comm_.rank() != 0) return nullptr;
  std::vector<RankReport> reports(comm_.size());
  std::memcpy(reports.data(), all.data(), all.size());
  std::vector<RankLoad> loads;
  for (const RankReport& r : reports) loads.push_back({r.particles, r.beams, r.ghosts});
  nlohmann::json out = rank_load_json(loads);
  nlohmann::json messages = nlohmann::json::array(), bytes_sent = nlohmann::json::array(),
                 wait = nlohmann::json::array(), halo = nlohmann::json::array();
  for (const RankReport& r : reports) {
    const double steps = r.steps > 0 ? static_cast<double>(r.steps) : 1.0;
    messages.push_back(r.step_messages / steps);
    bytes_sent.push_back(r.step_bytes / steps);
    halo.push_back(r.halo_s);
    wait.push_back(r.wait_s);
  }
  out["halo_width_mm"] = x.settings().width_m * 1e3;
  out["halo_rebuilds"] = reports.front().halo_rebuilds;
  out["ghost_messages_per_step_per_rank"] = messages;
  out["ghost_bytes_per_step_per_rank"] = bytes_sent;
  out["halo_s_per_rank"] = halo;
  out["communication_wait_s_per_rank"] = wait;
  // The whole model to rank 0 for the analysis (fragments, fits, the state hash): the last
  // gather before this summary.
  out["final_gather"] = {{"bytes", gather_bytes_}, {"s", gather_s_}};
  return out;
}

}  // namespace

std::unique_ptr<RankPart> MpiRankSplit::split(Model& whole,
                                              std::vector<std::unique_ptr<Load>>& loads,
                                              double skin_m, double dt_s) {
  const HaloSettings s = HaloSettings::for_model(whole, skin_m, dt_s);
  RankModel local = decompose(comm_, whole, s);
  const ParticleRenumbering to_local = std::move(local.global_to_local);
  auto part = std::make_unique<MpiRankPart>(comm_, std::move(local));
  // The loads bind to the part's model where it will stay.
  part->split_loads(loads, to_local);
  whole = Model{};
  return part;
}

}  // namespace brisance::parallel
