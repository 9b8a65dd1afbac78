#include "engine/analysis/regions.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/analysis/region_segmented.h"
#include "engine/common/error.h"

namespace brisance::analysis {
namespace {

std::string num(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

std::vector<std::size_t> range(std::size_t a, std::size_t b) {
  std::vector<std::size_t> idx;
  for (std::size_t i = a; i < b; ++i) idx.push_back(i);
  return idx;
}

LineSums sums_of(const NsData& d, const std::vector<std::size_t>& idx) {
  LineSums s;
  for (auto i : idx) s.add(std::log(d.points[i].s), std::log(d.points[i].n));
  return s;
}

void check_window(const std::pair<double, double>& w, const char* name) {
  if (!(std::isfinite(w.first) && std::isfinite(w.second) && w.first >= 0 && w.second > w.first))
    throw InputError(name, std::string("--") + name + " window [" + num(w.first) + ", " +
                               num(w.second) + "]: need finite 0 ≤ LO < HI");
}

// A window may not use a bin next to a non-monotone row: neither a suspect point inside it nor
// the dropped (negative) bin between the two rows.
void check_suspect_rows(const NsData& d, const std::pair<double, double>& w, const char* name,
                        const std::vector<std::size_t>& idx) {
  const double lo = w.first * (1 - 1e-9), hi = w.second * (1 + 1e-9);
  for (std::size_t r = 0; r < d.suspect_rows.size(); ++r) {
    const SuspectRows& s = d.suspect_rows[r];
    bool uses = s.prev_mesh_mm >= lo && s.mesh_mm <= hi;
    std::string bins;
    for (auto i : idx) {
      if (d.points[i].suspect != static_cast<int>(r)) continue;
      uses = true;
      bins += (bins.empty() ? "" : ", ") + num(d.points[i].x_lo_mm) + "–" +
              num(d.points[i].x_hi_mm) + " mm";
    }
    if (!uses) continue;
    const std::string region = std::string(name) == "fine" ? "fine" : "intermediate";
    throw InputError("row " + std::to_string(s.line) + "/mpf_percent",
                     s.describe() + "; the " + region + " window [" + num(w.first) + ", " +
                         num(w.second) + "] mm uses " +
                         (bins.empty() ? "the bin between these rows" : "the bins " + bins) +
                         ". Drop the row you believe is wrong (--drop-row " + num(s.mesh_mm) +
                         " or --drop-row " + num(s.prev_mesh_mm) +
                         ") or choose a window that leaves these bins out");
  }
}

Region skipped_region(const std::string& why) {
  Region r;
  r.skipped = true;
  r.reason = why;
  return r;
}

// The boulders: usable points from `begin` up to the first suspect point.
Region boulder_region(const NsData& d, std::size_t begin) {
  std::size_t end = begin;
  while (end < d.points.size() && d.points[end].suspect < 0) ++end;
  Region r = fit_region(d, range(begin, end));
  if (!r.ok) r.reason = "boulders: " + r.reason + " above the intermediate region";
  return r;
}

void search_both(const NsData& d, const RegionOptions& o, RegionAnalysis& ra) {
  const std::size_t N = d.points.size();
  if (d.source == "sieve") {
    ra.detector = "thesis_criteria";
    ra.detection = detect_two_regions(d, ra.criteria);
    const Detection& det = *ra.detection;
    for (const auto& w : det.warnings) ra.warnings.push_back(w);
    if (!det.ok) {
      ra.fine.reason = ra.intermediate.reason = det.reason;
      return;
    }
    const BreakCandidate& c = det.candidates[det.chosen];
    ra.fine = fit_region(d, range(c.fine.begin, c.k));
    ra.intermediate = fit_region(d, range(c.k, c.inter.end));
    ra.fine_stop = c.fine.stop_reason;
    ra.inter_stop = c.inter.stop_reason;
    ra.excluded_head = c.fine.begin;
    ra.excluded_tail = N - c.inter.end;
    if (c.kind != BreakCandidate::Kind::none) {
      ra.break_F = c.kind == BreakCandidate::Kind::kink ? c.tests.F_grad : c.tests.F_int;
      ra.break_p = c.kind == BreakCandidate::Kind::kink ? c.tests.p_grad : c.tests.p_int;
    }
    if (o.regions == 3) ra.boulders = boulder_region(d, c.inter.end);
    return;
  }
  ra.detector = "segmented_bic";
  const auto split = segmented_split(d);
  if (!split) {
    ra.fine.reason = ra.intermediate.reason =
        "automatic regions need ≥ 6 n(s) points; got " + std::to_string(N);
    return;
  }
  ra.fine = fit_region(d, range(split->head, split->fine_end));
  ra.intermediate = fit_region(d, range(split->fine_end, split->inter_end));
  ra.excluded_head = split->head;
  ra.excluded_tail = N - split->inter_end;
  ra.break_F = split->break_F;
  ra.break_p = split->break_p;
  if (ra.break_p && !(*ra.break_p < 0.05))
    ra.warnings.push_back("automatic regions: the break between fine and intermediate is not "
                          "significant (Chow test p = " + num(*ra.break_p) + ")");
  if (o.regions == 3) ra.boulders = boulder_region(d, split->inter_end);
}

}  // namespace

std::vector<std::size_t> points_in_window(const NsData& data, double lo, double hi) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const auto& p = data.points[i];
    if (p.x_lo_mm >= lo * (1 - 1e-9) && p.x_hi_mm <= hi * (1 + 1e-9)) idx.push_back(i);
  }
  return idx;
}

Region fit_region(const NsData& data, std::vector<std::size_t> idx) {
  Region r;
  r.points = std::move(idx);
  std::vector<double> x, y;
  for (auto i : r.points) {
    x.push_back(std::log(data.points[i].s));
    y.push_back(std::log(data.points[i].n));
  }
  if (!r.points.empty()) {
    r.window = {data.points[r.points.front()].x_lo_mm, data.points[r.points.back()].x_hi_mm};
    r.s_range = {data.points[r.points.front()].s, data.points[r.points.back()].s};
  }
  r.line = fit_line(x, y);
  if (r.points.size() < 3) {
    r.reason = "region has " + std::to_string(r.points.size()) + " points; need ≥ 3";
  } else if (!r.line.ok) {
    r.reason = "region points have a single size";
  } else {
    r.ok = true;
  }
  return r;
}

Comparison compare_regions(const NsData& data, const Region& a, const Region& b) {
  if (!a.ok || !b.ok) {
    Comparison c;
    c.reason = a.skipped || b.skipped ? "one region only" : "both regions need ≥ 3 points";
    return c;
  }
  return napier_munn(sums_of(data, a.points), sums_of(data, b.points));
}

RegionAnalysis analyze_regions(const NsData& d, const RegionOptions& o) {
  if (o.regions < 1 || o.regions > 3)
    throw InputError("regions", "--regions " + std::to_string(o.regions) +
                                    ": allowed 1 (one power law), 2 (fine, intermediate) or 3 "
                                    "(fine, intermediate, boulders)");
  if (o.regions == 1 && o.inter)
    throw InputError("regions", "--regions 1 fits a single (fine) region; --inter needs 2 or 3");
  RegionAnalysis ra;
  ra.regions = o.regions;
  ra.criteria = o.detect;
  if (d.source != "sieve") ra.criteria.table_e_mm.reset();
  if (o.fine) check_window(*o.fine, "fine");
  if (o.inter) check_window(*o.inter, "inter");
  std::vector<std::size_t> fine_idx, inter_idx;
  if (o.fine) {
    fine_idx = points_in_window(d, o.fine->first, o.fine->second);
    check_suspect_rows(d, *o.fine, "fine", fine_idx);
  }
  if (o.inter) {
    inter_idx = points_in_window(d, o.inter->first, o.inter->second);
    check_suspect_rows(d, *o.inter, "inter", inter_idx);
  }
  const std::size_t m0 = std::max<std::size_t>(ra.criteria.min_points, 3);
  // A searched region grows from the min_points usable points next to the given one.
  auto seed_ok = [&](std::size_t a, std::size_t b) {
    if (b > d.points.size() || a >= b) return false;
    for (std::size_t i = a; i < b; ++i)
      if (d.points[i].suspect >= 0) return false;
    return true;
  };
  if (o.regions == 1) {
    ra.intermediate = skipped_region("one region asked (--regions 1)");
    if (o.fine) {
      ra.method = "given";
      ra.fine = fit_region(d, fine_idx);
      ra.fine.window = *o.fine;
    } else {
      ra.method = "auto";
      ra.detector = "longest_straight_range";
      const GrownRange g = detect_one_region(d, ra.criteria);
      ra.fine = fit_region(d, range(g.begin, g.end));
      ra.fine_stop = g.stop_reason;  // both ends: "below: …; above: …"
      ra.excluded_head = g.begin;
      ra.excluded_tail = d.points.size() - g.end;
      if (g.end == g.begin) ra.fine.reason = g.stop_reason;
    }
  } else if (o.fine && o.inter) {
    ra.method = "given";
    ra.fine = fit_region(d, fine_idx);
    ra.intermediate = fit_region(d, inter_idx);
    // Report the window asked for, not just the covered span.
    ra.fine.window = *o.fine;
    ra.intermediate.window = *o.inter;
    if (o.regions == 3)
      ra.boulders = boulder_region(d, inter_idx.empty() ? d.points.size() : inter_idx.back() + 1);
  } else if (o.fine) {
    ra.method = "given_fine";
    ra.detector = "prediction_interval_growth";
    ra.fine = fit_region(d, fine_idx);
    ra.fine.window = *o.fine;
    const std::size_t k = fine_idx.empty() ? 0 : fine_idx.back() + 1;
    if (fine_idx.empty() || !seed_ok(k, k + m0)) {
      ra.intermediate.reason = "no " + std::to_string(m0) +
                               " usable points right above the fine window to start the "
                               "intermediate region";
    } else {
      const GrownRange g = grow_range(d, k, k + m0, true, ra.criteria.alpha);
      ra.intermediate = fit_region(d, range(k, g.end));
      ra.inter_stop = g.stop_reason;
      ra.excluded_tail = d.points.size() - g.end;
      if (o.regions == 3) ra.boulders = boulder_region(d, g.end);
    }
  } else if (o.inter) {
    ra.method = "given_intermediate";
    ra.detector = "prediction_interval_growth";
    ra.intermediate = fit_region(d, inter_idx);
    ra.intermediate.window = *o.inter;
    const std::size_t k = inter_idx.empty() ? 0 : inter_idx.front();
    if (k < m0 || !seed_ok(k - m0, k)) {
      ra.fine.reason = "no " + std::to_string(m0) +
                       " usable points right below the intermediate window to start the fine "
                       "region";
    } else {
      const GrownRange g = grow_range(d, k - m0, k, false, ra.criteria.alpha);
      ra.fine = fit_region(d, range(g.begin, k));
      ra.fine_stop = g.stop_reason;
      ra.excluded_head = g.begin;
    }
    if (o.regions == 3)
      ra.boulders = boulder_region(d, inter_idx.empty() ? d.points.size() : inter_idx.back() + 1);
  } else {
    ra.method = "auto";
    search_both(d, o, ra);
  }
  if (o.regions < 3) ra.boulders = skipped_region("boulders not asked (--regions 3 fits them)");
  for (const auto& s : d.suspect_rows) {
    std::string bins;
    for (const auto& p : d.points)
      if (p.suspect >= 0 && &d.suspect_rows[p.suspect] == &s)
        bins += (bins.empty() ? "" : ", ") + num(p.x_lo_mm) + "–" + num(p.x_hi_mm) + " mm";
    ra.warnings.push_back(s.describe() + "; " +
                          (bins.empty() ? std::string("no bin next to it is used")
                                        : "the bins " + bins + " next to it are left out of "
                                          "the regions and the law fit") +
                          " (outside the fitted windows); --drop-row " + num(s.mesh_mm) +
                          " or --drop-row " + num(s.prev_mesh_mm) + " removes a row");
  }
  for (const auto* r : {&ra.fine, &ra.intermediate, &ra.boulders}) {
    if (r->ok || r->skipped) continue;
    const char* name = r == &ra.fine ? "fine" : r == &ra.intermediate ? "intermediate" : "boulders";
    ra.warnings.push_back(std::string(name) + " region: " + r->reason);
  }
  ra.comparison = compare_regions(d, ra.fine, ra.intermediate);
  return ra;
}

}  // namespace brisance::analysis
