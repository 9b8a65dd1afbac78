#include "engine/parallel/rank_state.h"

#include <array>
#include <cstdint>

#include "engine/parallel/bytes.h"

namespace brisance::parallel {

namespace {

template <class S>
auto exact_sums(S& s) {
  return std::array{&s.damping_dissipated_J, &s.bond_damping_dissipated_J, &s.broken_energy_J,
                    &s.broken_power_W,       &s.contact_onset_J,          &s.contact_power_kicks_W,
                    &s.contact_rate_eighths, &s.contact_power_W,          &s.contact_rate};
}

template <class B>
auto bond_arrays(B& b) {
  return std::array{&b.fx, &b.fy, &b.fz, &b.tx, &b.ty, &b.tz};
}

/// Beams of this rank's store that broke and wait for compaction (only > 0 matters).
std::uint64_t broken_in_store(const Model& m) {
  std::uint64_t n = 0;
  for (std::size_t k = 0; k < m.beams.size(); ++k) n += m.owns(m.beams.i[k]) && !m.beams.intact[k];
  return n;
}

}  // namespace

Contacts::ListState unbuilt_contact_lists() {
  Contacts::ListState s;
  s.nbr_offset.assign(1, 0);
  s.bonds_beam_count = SIZE_MAX;
  s.tagged_at_build = SIZE_MAX;
  return s;
}

SimulationState gather_state(Comm& comm, MpiRankExchange& exchange, const Model& local,
                             const SimulationState& mine, const std::vector<LoadStateMap>& loads) {
  SimulationState whole = mine;
  std::array<ExactSum, 9> sums;
  for (std::size_t k = 0; k < sums.size(); ++k) sums[k] = *exact_sums(mine)[k];
  exchange.sum(sums);
  for (std::size_t k = 0; k < sums.size(); ++k) *exact_sums(whole)[k] = sums[k];
  std::array<std::int64_t, 2> counts{static_cast<std::int64_t>(mine.broken_total),
                                     static_cast<std::int64_t>(broken_in_store(local))};
  comm.sum_in_place(counts);
  whole.broken_total = static_cast<std::uint64_t>(counts[0]);
  whole.broken_since_compact = static_cast<std::uint64_t>(counts[1]);

  const Halo& halo = exchange.halo();
  const bool damped = !mine.bond_damping.fx.empty();
  std::vector<std::array<double, 6>> rows(damped ? halo.owned_count : 0);
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (std::size_t a = 0; a < 6; ++a) rows[k][a] = (*bond_arrays(mine.bond_damping)[a])[halo.owned_begin + k];
  const std::vector<std::array<double, 6>> all = from_bytes<std::array<double, 6>>(comm.gather_to_root(to_bytes(rows)));
  for (auto* v : bond_arrays(whole.bond_damping)) v->clear();
  if (damped && comm.rank() == 0)
    for (std::size_t a = 0; a < 6; ++a) {
      std::vector<double>& v = *bond_arrays(whole.bond_damping)[a];
      v.resize(all.size());
      for (std::size_t k = 0; k < all.size(); ++k) v[k] = all[k][a];
    }
  whole.contacts = unbuilt_contact_lists();
  for (std::size_t k = 0; k < loads.size(); ++k) whole.loads[k] = loads[k].whole(comm, mine.loads[k]);
  if (comm.rank() != 0) return SimulationState{};
  return whole;
}

SimulationState scatter_state(bool root, const Halo& halo, const Model& local, SimulationState whole,
                              const std::vector<LoadStateMap>& loads) {
  SimulationState s = std::move(whole);
  if (!root) {
    for (ExactSum* x : exact_sums(s)) *x = ExactSum();
    s.broken_total = 0;
  }
  s.broken_since_compact = broken_in_store(local);
  if (!s.bond_damping.fx.empty()) {
    const std::size_t n = local.particles.size();
    for (auto* v : bond_arrays(s.bond_damping)) {
      std::vector<double> mine(n, 0.0);
      for (std::size_t k = 0; k < n; ++k)
        if (const std::uint64_t g = halo.global_of(k); g != Halo::kNone && g < v->size()) mine[k] = (*v)[g];
      *v = std::move(mine);
    }
  }
  s.contacts = unbuilt_contact_lists();
  for (std::size_t k = 0; k < loads.size(); ++k) s.loads[k] = loads[k].rank_share(s.loads[k]);
  return s;
}

}  // namespace brisance::parallel
