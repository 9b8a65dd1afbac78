#include "engine/parallel/partition.h"

#include <algorithm>
#include <string>

#include "engine/common/error.h"

namespace brisance::parallel {

int Partition::owner(std::uint64_t g) const {
  const auto it = std::upper_bound(first.begin(), first.end(), g);
  return static_cast<int>(it - first.begin()) - 1;
}

double Partition::imbalance() const {
  if (ranks() <= 0 || first.back() == 0) return 1.0;
  std::uint64_t most = 0;
  for (int r = 0; r < ranks(); ++r) most = std::max(most, count(r));
  return static_cast<double>(most) * ranks() / static_cast<double>(first.back());
}

Partition partition_blocks(std::uint64_t n_particles, int ranks, std::size_t block_particles) {
  const std::uint64_t blocks = (n_particles + block_particles - 1) / block_particles;
  if (ranks < 1 || blocks < static_cast<std::uint64_t>(ranks))
    throw InputError("ranks", "the scene's " + std::to_string(n_particles) + " particles make " +
                                  std::to_string(blocks) + " blocks of " +
                                  std::to_string(block_particles) + ", fewer than the " +
                                  std::to_string(ranks) +
                                  " ranks asked for; run on at most that many ranks");
  Partition p;
  p.block_particles = block_particles;
  p.first.resize(ranks + 1);
  // Every block but the last holds block_particles, so equal block counts (±1) are equal
  // particle counts to within one block; the larger shares go to the first ranks, and the last
  // rank, whose last block may be short, gets a smaller share.
  for (int r = 0; r <= ranks; ++r) {
    const std::uint64_t b = blocks * static_cast<std::uint64_t>(r) / ranks;
    p.first[r] = std::min<std::uint64_t>(n_particles, b * block_particles);
  }
  return p;
}

nlohmann::json rank_load_json(const std::vector<RankLoad>& per_rank) {
  nlohmann::json out;
  out["count"] = per_rank.size();
  auto series = [&](const char* name, auto get) {
    nlohmann::json values = nlohmann::json::array();
    double sum = 0, most = 0;
    for (const RankLoad& r : per_rank) {
      const double v = static_cast<double>(get(r));
      values.push_back(get(r));
      sum += v;
      most = std::max(most, v);
    }
    out[std::string(name) + "_per_rank"] = values;
    const double mean = per_rank.empty() ? 0.0 : sum / per_rank.size();
    out[std::string(name) + "_imbalance"] = mean > 0 ? most / mean : 1.0;
  };
  series("particles", [](const RankLoad& r) { return r.particles; });
  series("beams", [](const RankLoad& r) { return r.beams; });
  series("ghosts", [](const RankLoad& r) { return r.ghosts; });
  return out;
}

}  // namespace brisance::parallel
