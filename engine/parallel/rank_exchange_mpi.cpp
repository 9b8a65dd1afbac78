#include "engine/parallel/rank_exchange_mpi.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace brisance::parallel {

namespace {
using clock_type = std::chrono::steady_clock;
double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}
}  // namespace

HaloSettings HaloSettings::for_model(const Model& global, double skin_m, double dt_s) {
  double r_max = 0, r_min = 0;
  for (double r : global.particles.radius) {
    r_max = std::max(r_max, r);
    if (r > 0) r_min = r_min == 0 ? r : std::min(r_min, r);
  }
  HaloSettings s;
  // Half a particle of slack: a rebuild when the fastest particle has moved a quarter diameter.
  s.margin_m = r_min;
  s.width_m = 2 * r_max + skin_m + s.margin_m;
  s.dt_s = dt_s;
  return s;
}

std::optional<ParticleRenumbering> MpiRankExchange::refresh_ghosts(Model& m) {
  const auto t0 = clock_type::now();
  ++steps_;
  const ParticleStore& p = m.particles;
  double v2 = 0;
  for (std::size_t i = m.owned_begin(); i < m.owned_end(); ++i)
    v2 = std::max(v2, p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  moved_bound_m_ += settings_.dt_s * std::sqrt(v2);
  if (comm_.max(moved_bound_m_) > 0.5 * settings_.margin_m) {
    // Broken beams go first: an intact beam is then held by both its ends' ranks, which is what
    // lets each rank find the partners it must keep by itself.
    m.beams.compact();
    const GlobalBeamEnds ends = global_beam_ends(halo_, m.beams);
    ParticleRenumbering r = build_halo(comm_, part_, halo_, m, ends, settings_.width_m);
    moved_bound_m_ = 0;
    ++rebuilds_;
    halo_s_ += seconds_since(t0);
    return r;
  }
  const CommStats before = comm_.stats();
  refresh_ghost_state(comm_, halo_, m.particles);
  step_messages_ += comm_.stats().messages - before.messages;
  step_bytes_ += comm_.stats().bytes - before.bytes;
  halo_s_ += seconds_since(t0);
  return std::nullopt;
}

void MpiRankExchange::refresh_ghost_tags(Model& m) {
  const auto t0 = clock_type::now();
  const CommStats before = comm_.stats();
  parallel::refresh_ghost_tags(comm_, halo_, m.particles);
  step_messages_ += comm_.stats().messages - before.messages;
  step_bytes_ += comm_.stats().bytes - before.bytes;
  halo_s_ += seconds_since(t0);
}

void MpiRankExchange::sum(std::span<ExactSum> values) {
  std::vector<std::int64_t> words;
  words.reserve(values.size() * ExactSum::kWords);
  for (const ExactSum& v : values) {
    const ExactSum::Words w = v.words();
    words.insert(words.end(), w.begin(), w.end());
  }
  comm_.sum_in_place(words);
  for (std::size_t k = 0; k < values.size(); ++k) {
    ExactSum::Words w;
    std::copy_n(words.begin() + k * ExactSum::kWords, ExactSum::kWords, w.begin());
    values[k] = ExactSum::from_words(w);
  }
}

}  // namespace brisance::parallel
