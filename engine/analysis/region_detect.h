#pragma once
// Automatic fine/intermediate regions of sieving data by the thesis's own criteria (Paper IV
// §III.B, thesis Appendices C–E), documented for users in engine/analysis/README.md:
//
// 1. Every position between two n(s) points is a candidate break. From it the fine region grows
//    towards smaller sizes and the intermediate region towards larger ones, one point at a time,
//    starting from the min_points points next to the break; a region stops at the first point
//    outside the (1 − alpha) prediction interval of its own line (t distribution), at a suspect
//    point (a non-monotone sieve row) or at the end of the data. What lies beyond is the
//    under-resolved head below the fines and the boulders above the intermediate region.
// 2. Between the two regions the Napier-Munn tests are made. A candidate is a kink when the
//    gradient test is significant (p_grad < alpha) and the fine region is steeper with a
//    crushing exponent (β > 2; Eq. 3.1, Paper IV β ≈ 2.2); otherwise an offset break when the
//    intercept test is significant (p_int < alpha) and the intermediate line lies below the
//    fine line (fewer fragments: the offset of Paper IV); otherwise no break.
// 3. The most significant break (p of its test) wins among those that end the fine region
//    inside the Table E limits (0.25–2 mm: where the thesis found the kink or offset in every
//    experiment); outside them only when no significant break lies inside (with a warning).
//    When nothing is significant, the candidate with the smallest offset p-value is kept, with
//    a warning.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/analysis/napier_munn.h"
#include "engine/analysis/ns_data.h"

namespace brisance::analysis {

struct DetectOptions {
  double alpha = 0.05;         ///< level of every test (the thesis's 5 %)
  std::size_t min_points = 3;  ///< smallest region (Table D has 3-point fine regions)
  /// Where the fine region may end (mm, its last bin's upper edge); the thesis's Table E range.
  /// nullopt: no preference (data without a length scale in mm).
  std::optional<std::pair<double, double>> table_e_mm = std::make_pair(0.25, 2.0);
};

/// A half-open range [begin, end) of point indices and why it stops where it does.
struct GrownRange {
  std::size_t begin = 0, end = 0;
  std::string stop_reason;
};

struct BreakCandidate {
  std::size_t k = 0;          ///< first point of the intermediate region
  GrownRange fine, inter;     ///< fine = [fine.begin, k), inter = [k, inter.end)
  double break_mm = 0;        ///< shared bin edge of the points k−1 and k
  bool in_table_e = false;
  double fine_slope = 0, inter_slope = 0;
  Comparison tests;           ///< Napier-Munn fine vs intermediate
  enum class Kind { none, offset, kink } kind = Kind::none;
  bool chosen = false;
  std::string reason;         ///< why chosen, or why it lost
};

struct Detection {
  bool ok = false;
  std::string reason;                    ///< why not ok (too few usable points)
  std::size_t chosen = 0;                ///< index into candidates
  std::vector<BreakCandidate> candidates;
  std::vector<std::string> warnings;
};

/// Grows [begin, end) one point at a time (upward when `up`, else downward) while the next
/// point lies inside the (1 − alpha) prediction interval of the range's least-squares line.
/// Suspect points stop it. Borrows `data`; the range must hold ≥ 3 points of different size.
GrownRange grow_range(const NsData& data, std::size_t begin, std::size_t end, bool up,
                      double alpha);

/// The two-region search of the file comment over the points of `data` (ascending s).
Detection detect_two_regions(const NsData& data, const DetectOptions& options);

/// The longest straight range: every min_points seed grown both ways, most points wins (then
/// the smaller residual variance).
GrownRange detect_one_region(const NsData& data, const DetectOptions& options);

const char* to_string(BreakCandidate::Kind k);

}  // namespace brisance::analysis
