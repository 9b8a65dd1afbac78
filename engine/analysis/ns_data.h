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
};

struct NsData {
  std::vector<NsPoint> points;  ///< ascending s
  std::string source;           ///< "sieve" | "fragments" | "n_s"
  double x_min_mm = 0;          ///< length scale of s (sieve: smallest mesh; fragments: grain)
  std::vector<std::string> warnings;
};

}  // namespace brisance::analysis
