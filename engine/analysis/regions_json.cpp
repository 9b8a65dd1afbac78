// The `regions` object of the result (DESIGN §7) and its `auto` part: how missing windows were
// found, the candidates considered and why each lost.
#include <cmath>

#include "engine/analysis/json_util.h"
#include "engine/analysis/regions.h"

namespace brisance::analysis {
namespace {

nlohmann::json pair_json(const std::pair<double, double>& p) {
  return {finite_or_null(p.first), finite_or_null(p.second)};
}

nlohmann::json region_json(const Region& r) {
  nlohmann::json j;
  if (!r.ok) {
    j["status"] = r.skipped ? "skipped" : "failed";
    j["reason"] = r.reason;
    j["n_points"] = r.points.size();
    j["window_mm"] = pair_json(r.window);
    for (const char* k : {"slope", "slope_err", "lnC", "lnC_err", "r2", "adj_r2"}) j[k] = nullptr;
    return j;
  }
  j["status"] = "ok";
  j["slope"] = finite_or_null(r.line.slope);
  j["slope_err"] = finite_or_null(r.line.slope_err);
  j["lnC"] = finite_or_null(r.line.intercept);
  j["lnC_err"] = finite_or_null(r.line.intercept_err);
  j["n_points"] = r.points.size();
  j["r2"] = finite_or_null(r.line.r2);
  j["adj_r2"] = finite_or_null(r.line.adj_r2);
  j["residual_sd"] = finite_or_null(std::sqrt(r.line.residual_var));
  j["window_mm"] = pair_json(r.window);
  j["s_range"] = pair_json(r.s_range);
  return j;
}

nlohmann::json comparison_json(const Comparison& k) {
  nlohmann::json c;
  if (k.ok) {
    c["status"] = "ok";
  } else {
    c["status"] = "failed";
    c["reason"] = k.reason;
  }
  auto put = [&](const char* name, double v) { c[name] = k.ok ? finite_or_null(v) : nullptr; };
  put("F_resvar", k.F_resvar);
  put("p_resvar", k.p_resvar);
  put("F_grad", k.F_grad);
  put("p_grad", k.p_grad);
  put("F_int", k.F_int);
  put("p_int", k.p_int);
  if (k.ok) {
    c["df_resvar"] = {k.df_resvar_num, k.df_resvar_den};
    c["df_grad"] = {1, k.df_grad};
    c["df_int"] = {1, k.df_int};
  }
  return c;
}

nlohmann::json criteria_json(const DetectOptions& o) {
  return {{"alpha", o.alpha},
          {"min_points", o.min_points},
          {"table_e_mm", o.table_e_mm ? pair_json(*o.table_e_mm) : nlohmann::json(nullptr)}};
}

nlohmann::json candidate_json(const NsData& d, const BreakCandidate& c) {
  const auto& first = d.points[c.fine.begin];
  const auto& last = d.points[c.inter.end - 1];
  return {{"break_mm", finite_or_null(c.break_mm)},
          {"fine_window_mm", {finite_or_null(first.x_lo_mm), finite_or_null(c.break_mm)}},
          {"intermediate_window_mm", {finite_or_null(c.break_mm), finite_or_null(last.x_hi_mm)}},
          {"fine_points", c.k - c.fine.begin},
          {"intermediate_points", c.inter.end - c.k},
          {"fine_slope", finite_or_null(c.fine_slope)},
          {"intermediate_slope", finite_or_null(c.inter_slope)},
          {"p_int", finite_or_null(c.tests.p_int)},
          {"p_grad", finite_or_null(c.tests.p_grad)},
          {"offset", c.tests.offset < 0 ? "down" : "up"},
          {"in_table_e", c.in_table_e},
          {"kind", to_string(c.kind)},
          {"verdict", c.chosen ? "chosen" : "lost"},
          {"reason", c.reason}};
}

nlohmann::json auto_json(const NsData& d, const RegionAnalysis& r) {
  nlohmann::json a;
  a["detector"] = r.detector;
  a["criteria"] = criteria_json(r.criteria);
  a["excluded_head_points"] = r.excluded_head;
  a["excluded_tail_points"] = r.excluded_tail;
  if (!r.fine_stop.empty()) a[r.regions == 1 ? "region_ends" : "fine_start"] = r.fine_stop;
  if (!r.inter_stop.empty()) a["intermediate_end"] = r.inter_stop;
  if (r.fine.ok) a["fine_window_mm"] = pair_json(r.fine.window);
  if (r.intermediate.ok) a["intermediate_window_mm"] = pair_json(r.intermediate.window);
  if (r.detection && r.detection->ok) {
    const BreakCandidate& c = r.detection->candidates[r.detection->chosen];
    a["break_mm"] = finite_or_null(c.break_mm);
    a["break_kind"] = to_string(c.kind);
    a["candidates"] = nlohmann::json::array();
    for (const auto& k : r.detection->candidates) a["candidates"].push_back(candidate_json(d, k));
  }
  if (r.detection && !r.detection->ok) a["reason"] = r.detection->reason;
  return a;
}

}  // namespace

nlohmann::json to_json(const NsData& d, const RegionAnalysis& r) {
  nlohmann::json j;
  j["method"] = r.method;
  j["regions_asked"] = r.regions;
  j["fine"] = region_json(r.fine);
  j["intermediate"] = region_json(r.intermediate);
  if (r.regions == 3) j["boulders"] = region_json(r.boulders);
  j["comparison"] = comparison_json(r.comparison);
  if (!r.detector.empty()) j["auto"] = auto_json(d, r);
  if (r.method == "auto") {
    j["excluded_head_points"] = r.excluded_head;
    j["excluded_tail_points"] = r.excluded_tail;
  }
  if (r.break_F) {
    j["break_F"] = finite_or_null(*r.break_F);
    j["break_p"] = finite_or_null(*r.break_p);
  }
  j["lnC_convention"] =
      "ln n = lnC + slope ln s with the Appendix A prefactor C = 1 and MPF in percent; the "
      "thesis's ln C equals this + ln(1e5) for sieve data";
  j["warnings"] = r.warnings;
  return j;
}

}  // namespace brisance::analysis
