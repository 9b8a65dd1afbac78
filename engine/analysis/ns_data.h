#pragma once
// n(s) as the fits and regressions see it: one point per bin, with the bin's edges in s and in
// screen size x, so a window can select whole bins and count data can be fitted as bin averages.
#include <cstdint>
#include <string>
#include <vector>

namespace brisance::analysis {

struct NsPoint {
  double s = 0;          ///< representative size (particles, or (x/x_min)³ for sieve data)
  double n = 0;          ///< fragments per unit s
  double s_lo = 0, s_hi = 0;        ///< bin edges in s
  double x_lo_mm = 0, x_hi_mm = 0;  ///< bin edges in screen size (mm); s edges when unknown
  double weight = 1;     ///< inverse variance of ln n, up to a common factor
  bool bin_average = false;  ///< compare the model as an average over [s_lo, s_hi]
  std::uint64_t count = 0;   ///< fragments in the bin (count data), 0 for sieve data
  int suspect = -1;  ///< index into NsData::suspect_rows when the bin touches one, else -1
};

/// Two neighbouring sieve rows whose MPF decreases with mesh size: one of them is wrong, so
/// every bin touching either row is suspect (kept in n(s), never fitted).
struct SuspectRows {
  int line = 0, prev_line = 0;  ///< 1-based lines of the lower row and of the one before it
  double mesh_mm = 0, mpf_percent = 0, prev_mesh_mm = 0, prev_mpf_percent = 0;
  std::string describe() const;  ///< "row 23 (80 mm, 18.57 %) is below row 22 (63 mm, 47.03 %)"
};

struct NsData {
  std::vector<NsPoint> points;  ///< ascending s
  std::string source;           ///< "sieve" | "fragments" | "n_s"
  double x_min_mm = 0;          ///< length scale of s (sieve: smallest mesh; fragments: grain)
  std::vector<SuspectRows> suspect_rows;  ///< sieve data: non-monotone row pairs
  std::vector<std::string> warnings;
};

}  // namespace brisance::analysis
