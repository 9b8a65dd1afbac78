#pragma once
// n(s) and MPF(x) of a fragment list (simulation output).
#include <cstdint>
#include <vector>

#include "engine/analysis/ns_data.h"

namespace brisance::analysis {

struct HistogramOptions {
  std::uint64_t exact_up_to = 10;  ///< exact counts for s ≤ this
  int bins_per_decade = 10;        ///< logarithmic bins above
  std::uint64_t min_count = 10;    ///< sparse log bins are merged until they hold this many
};

/// n(s) from particle counts per fragment: exact counts for small s (bins of one integer,
/// edges s ± 1/2), logarithmic bins above (count / number of integers in the bin, compared with
/// the model as a bin average). Weight = count (inverse Poisson variance of ln n). Bins in x use
/// x = grain_mm · s^{1/3}. Empty input gives no points. O(N + s_max/bin) — no sort.
NsData fragments_to_ns(const std::vector<std::uint64_t>& size_particles, double grain_mm,
                       const HistogramOptions& options = {});

/// Cumulative mass fraction passing screens of size x (volume-equivalent diameter), sampled at
/// `per_decade` log-spaced screens from the smallest to the largest fragment, ending at 1.
std::vector<std::pair<double, double>> mpf_curve(const std::vector<double>& diameter_mm,
                                                 const std::vector<double>& mass,
                                                 int per_decade = 10);

}  // namespace brisance::analysis
