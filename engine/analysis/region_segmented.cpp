#include "engine/analysis/region_segmented.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/analysis/napier_munn.h"

namespace brisance::analysis {

std::optional<SegmentedSplit> segmented_split(const NsData& data) {
  const std::size_t N = data.points.size();
  std::vector<LineSums> prefix(N + 1);
  for (std::size_t i = 0; i < N; ++i) {
    prefix[i + 1] = prefix[i];
    prefix[i + 1].add(std::log(data.points[i].s), std::log(data.points[i].n));
  }
  // Two points lie on their line: a segment of < 3 points has no residual.
  auto seg_sse = [&](std::size_t a, std::size_t b) {
    return b - a < 3 ? 0.0 : (prefix[b] - prefix[a]).sse();
  };
  double best_bic = std::numeric_limits<double>::infinity();
  std::optional<SegmentedSplit> best;
  for (std::size_t h : {std::size_t{0}, std::size_t{2}, std::size_t{3}}) {
    // A head is an under-resolved range: flatter than any fragmentation exponent (> −1).
    if (h > 0 && (h + 6 > N || !((prefix[h] - prefix[0]).slope() > -1))) continue;
    for (std::size_t k = h + 3; k + 3 <= N; ++k) {
      for (std::size_t m = k + 3; m <= N; ++m) {
        const std::size_t T = N - m;
        if (T == 1) continue;
        const double sse = seg_sse(0, h) + seg_sse(h, k) + seg_sse(k, m) + seg_sse(m, N);
        const int n_seg = 2 + (T > 0) + (h > 0);
        const double bic = N * std::log(std::max(sse, 1e-300) / N) +
                           (3.0 * n_seg - 1) * std::log(static_cast<double>(N));
        if (bic < best_bic) {
          best_bic = bic;
          best = SegmentedSplit{h, k, m, std::nullopt, std::nullopt};
        }
      }
    }
  }
  if (!best) return best;
  const std::size_t h = best->head, k = best->fine_end, m = best->inter_end;
  const double sse1 = seg_sse(h, m), sse2 = seg_sse(h, k) + seg_sse(k, m);
  const double dof = m - h - 4.0;
  if (sse2 > 0 && dof > 0) {
    best->break_F = std::max(0.0, (sse1 - sse2) / 2 / (sse2 / dof));
    best->break_p = f_upper_p(*best->break_F, 2, dof);
  }
  return best;
}

}  // namespace brisance::analysis
