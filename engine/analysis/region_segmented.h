#pragma once
// The segmented regression used for automatic regions of fragment lists and n(s) input: an
// optional head [0,h) (h = 0, 2 or 3, allowed only when flatter than slope −1: an
// under-resolved range below the fines), fine [h,k), intermediate [k,m) (≥ 3 points each) and
// an optional tail [m,N) (≥ 2 points: the boulders). Every segment gets its own line; the split
// with the smallest BIC = N ln(SSE/N) + p ln N (p = 3 per segment − 1) wins.
#include <cstddef>
#include <optional>

#include "engine/analysis/ns_data.h"

namespace brisance::analysis {

struct SegmentedSplit {
  std::size_t head = 0, fine_end = 0, inter_end = 0;  ///< h, k, m
  /// Chow test of two lines against one on [h, m), when it has residual degrees of freedom.
  std::optional<double> break_F, break_p;
};

/// nullopt when there are fewer than 6 points.
std::optional<SegmentedSplit> segmented_split(const NsData& data);

}  // namespace brisance::analysis
