#include "engine/analysis/size_distribution.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace brisance::analysis {

NsData fragments_to_ns(const std::vector<std::uint64_t>& sizes, double grain_mm,
                       const HistogramOptions& opt) {
  NsData d;
  d.source = "fragments";
  d.x_min_mm = grain_mm;
  if (sizes.empty()) return d;
  const std::uint64_t s_max = *std::max_element(sizes.begin(), sizes.end());
  // Exact counts in a dense array; larger sizes in log bins by index.
  const std::uint64_t E = opt.exact_up_to;
  std::vector<std::uint64_t> exact(E + 1, 0);
  const double e0 = E + 0.5;  // lower edge of the first log bin
  const double step = std::pow(10.0, 1.0 / opt.bins_per_decade);
  const int n_log =
      s_max > E ? static_cast<int>(std::floor(std::log(s_max / e0) / std::log(step))) + 1 : 0;
  std::vector<std::uint64_t> logc(std::max(n_log, 0), 0);
  std::vector<double> edge(n_log + 2);
  for (int b = 0; b < n_log + 2; ++b) edge[b] = e0 * std::pow(step, b);
  const double inv_log_step = 1 / std::log(step);
  for (const std::uint64_t s : sizes) {
    if (s <= E) {
      ++exact[s];
    } else {
      int b = static_cast<int>(std::floor(std::log(s / e0) * inv_log_step));
      b = std::clamp(b, 0, n_log - 1);
      // Floating edges: make sure integer s lands in the bin whose edges contain it.
      while (b > 0 && s < edge[b]) --b;
      while (b + 1 < n_log && s >= edge[b + 1]) ++b;
      ++logc[b];
    }
  }
  auto xs = [&](double s) { return grain_mm > 0 ? grain_mm * std::cbrt(s) : s; };
  for (std::uint64_t s = 1; s <= E; ++s) {
    if (exact[s] == 0) continue;
    NsPoint p;
    p.s = static_cast<double>(s);
    p.n = static_cast<double>(exact[s]);
    p.s_lo = s - 0.5;
    p.s_hi = s + 0.5;
    p.x_lo_mm = xs(p.s_lo);
    p.x_hi_mm = xs(p.s_hi);
    p.weight = static_cast<double>(exact[s]);
    p.count = exact[s];
    d.points.push_back(p);
  }
  // Integer edges of the log bins: bin b holds integers in [ceil(e_b), ceil(e_{b+1})).
  auto int_edge = [&](int b) { return std::ceil(edge[b]); };
  std::uint64_t acc = 0;
  double lo_int = 0;
  bool open = false;
  auto flush = [&](double hi_int) {  // integers [lo_int, hi_int)
    NsPoint p;
    p.s_lo = lo_int - 0.5;
    p.s_hi = hi_int - 0.5;
    const double width = hi_int - lo_int;
    p.s = std::sqrt(p.s_lo * p.s_hi);
    p.n = acc / width;
    p.x_lo_mm = xs(p.s_lo);
    p.x_hi_mm = xs(p.s_hi);
    p.weight = static_cast<double>(acc);
    p.count = acc;
    p.bin_average = true;
    d.points.push_back(p);
  };
  for (int b = 0; b < n_log; ++b) {
    if (!open) {
      lo_int = int_edge(b);
      acc = 0;
      open = true;
    }
    acc += logc[b];
    if (acc >= opt.min_count) {
      flush(int_edge(b + 1));
      open = false;
    }
  }
  if (open && acc > 0) {
    // A sparse tail: merge it into the previous log bin, if there is one.
    const double hi = static_cast<double>(s_max) + 1;
    if (!d.points.empty() && d.points.back().bin_average) {
      NsPoint prev = d.points.back();
      d.points.pop_back();
      lo_int = prev.s_lo + 0.5;
      acc += prev.count;
    }
    flush(hi);
  }
  return d;
}

std::vector<std::pair<double, double>> mpf_curve(const std::vector<double>& x_mm,
                                                 const std::vector<double>& mass,
                                                 int per_decade) {
  std::vector<std::pair<double, double>> out;
  if (x_mm.empty()) return out;
  const double x_lo = *std::min_element(x_mm.begin(), x_mm.end());
  const double x_hi = *std::max_element(x_mm.begin(), x_mm.end());
  const double total = [&] {
    double t = 0;
    for (double m : mass) t += m;
    return t;
  }();
  if (!(x_lo > 0) || !(total > 0)) return out;
  const int n_scr = std::max(1, static_cast<int>(std::ceil(std::log10(x_hi / x_lo) * per_decade)));
  std::vector<double> mass_in(n_scr + 1, 0.0);  // bin k: screens (k-1, k]
  const double r = std::log10(x_hi / x_lo);
  for (std::size_t i = 0; i < x_mm.size(); ++i) {
    int k = r > 0 ? static_cast<int>(std::ceil(std::log10(x_mm[i] / x_lo) / r * n_scr - 1e-9)) : 0;
    k = std::clamp(k, 0, n_scr);
    mass_in[k] += mass[i];
  }
  double cum = 0;
  for (int k = 0; k <= n_scr; ++k) {
    cum += mass_in[k];
    const double x = r > 0 ? x_lo * std::pow(x_hi / x_lo, static_cast<double>(k) / n_scr) : x_lo;
    out.emplace_back(x, k == n_scr ? 1.0 : std::min(1.0, cum / total));
  }
  return out;
}

}  // namespace brisance::analysis
