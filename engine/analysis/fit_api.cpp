#include "engine/analysis/fit_api.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/analysis/estimators.h"
#include "engine/analysis/json_util.h"
#include "engine/analysis/model_selection.h"
#include "engine/analysis/regions.h"
#include "engine/analysis/sieve.h"
#include "engine/analysis/size_distribution.h"
#include "engine/analysis/swebrec.h"
#include "engine/common/error.h"

namespace brisance::analysis {
namespace {

nlohmann::json ns_json(const NsData& d) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : d.points) a.push_back({p.s, p.n});
  return a;
}

nlohmann::json ns_bins_json(const NsData& d) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : d.points) {
    nlohmann::json b = {{"s", p.s}, {"n", p.n}, {"s_lo", p.s_lo}, {"s_hi", p.s_hi},
                        {"x_lo_mm", p.x_lo_mm}, {"x_hi_mm", p.x_hi_mm}};
    if (p.count) b["count"] = p.count;
    if (p.suspect >= 0) b["suspect_row"] = d.suspect_rows[p.suspect].line;
    a.push_back(b);
  }
  return a;
}

nlohmann::json mpf_json(const std::vector<std::pair<double, double>>& mpf) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& [x, f] : mpf) a.push_back({x, f});
  return a;
}

nlohmann::json swebrec_json(const std::vector<std::pair<double, double>>& mpf) {
  return {{"three_parameter", to_json(fit_swebrec(mpf, 3))},
          {"five_parameter", to_json(fit_swebrec(mpf, 5))}};
}

void check_law(const std::string& law) {
  if (law != "auto" && law != "eq3_1" && law != "eq3_2" && law != "none")
    throw InputError("analysis/fit",
                     "fit law '" + law + "' is not one of auto, eq3_1, eq3_2, none");
}

// The law is fitted without the bins next to a non-monotone sieve row; region point indices
// are renumbered to match (no region ever holds such a bin).
void fit_law(nlohmann::json& out, const NsData& d, const FitOptions& o, RegionAnalysis ra) {
  if (d.suspect_rows.empty()) {
    out["fit"] = fit_and_select(d, o.law, ra);
    return;
  }
  NsData kept = d;
  kept.points.clear();
  std::vector<std::size_t> renumber(d.points.size(), 0);
  for (std::size_t i = 0; i < d.points.size(); ++i) {
    renumber[i] = kept.points.size();
    if (d.points[i].suspect < 0) kept.points.push_back(d.points[i]);
  }
  for (Region* r : {&ra.fine, &ra.intermediate, &ra.boulders})
    for (auto& i : r->points) i = renumber[i];
  out["fit"] = fit_and_select(kept, o.law, ra);
}

// Regions, law fit; shared by every entry point.
void add_fits(nlohmann::json& out, const NsData& d, const FitOptions& o) {
  RegionOptions ro;
  ro.fine = o.fine_mm;
  ro.inter = o.inter_mm;
  ro.regions = o.regions;
  ro.detect.table_e_mm = o.table_e_mm;
  const RegionAnalysis ra = analyze_regions(d, ro);
  out["regions"] = to_json(d, ra);
  fit_law(out, d, o, ra);
}

nlohmann::json rows_json(const std::vector<SieveRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : rows)
    a.push_back({{"row", r.line}, {"mesh_mm", r.mesh_mm}, {"mpf_percent", r.mpf_percent}});
  return a;
}

}  // namespace

nlohmann::json analyze_fragments(const std::vector<std::uint64_t>& sizes,
                                 const std::vector<double>& volumes_m3, const FitOptions& o) {
  check_law(o.law);
  if (sizes.size() != volumes_m3.size())
    throw InputError("fragments", "fragment sizes (" + std::to_string(sizes.size()) +
                                      ") and volumes (" + std::to_string(volumes_m3.size()) +
                                      ") differ in length");
  double vol_total = 0, vol_max = 0;
  std::uint64_t particles = 0;
  std::vector<double> x_mm(sizes.size());
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i] == 0)
      throw InputError("fragments/" + std::to_string(i),
                       "fragment " + std::to_string(i) + " has 0 particles (must be ≥ 1)");
    const double v = volumes_m3[i];
    if (!(std::isfinite(v) && v > 0))
      throw InputError("fragments/" + std::to_string(i),
                       "fragment " + std::to_string(i) + " volume_m3 = " + std::to_string(v) +
                           ": must be finite and > 0");
    vol_total += v;
    vol_max = std::max(vol_max, v);
    particles += sizes[i];
    x_mm[i] = std::cbrt(6 * v / std::numbers::pi) * 1e3;
  }
  nlohmann::json out;
  nlohmann::json& fr = out["fragments"];
  fr["count"] = sizes.size();
  fr["particles"] = particles;
  if (sizes.empty()) {
    fr["largest_mass_fraction"] = nullptr;
    fr["n_s"] = nlohmann::json::array();
    fr["mpf"] = nlohmann::json::array();
    out["fit"] = {{"status", "failed"}, {"reason", "no fragments"}, {"selected", nullptr},
                  {"converged", false}, {"warnings", {"no fragments"}}};
    out["regions"] = {{"method", "none"}, {"fine", {{"status", "failed"}, {"reason", "no fragments"}}},
                      {"intermediate", {{"status", "failed"}, {"reason", "no fragments"}}},
                      {"comparison", {{"status", "failed"}, {"reason", "no fragments"}}}};
    return out;
  }
  fr["largest_mass_fraction"] = finite_or_null(vol_max / vol_total);
  const double grain_mm = std::cbrt(6 * (vol_total / particles) / std::numbers::pi) * 1e3;
  fr["grain_mm"] = finite_or_null(grain_mm);
  const NsData d = fragments_to_ns(sizes, grain_mm);
  fr["n_s"] = ns_json(d);
  const auto mpf = mpf_curve(x_mm, volumes_m3);
  fr["mpf"] = mpf_json(mpf);
  out["n_s_bins"] = ns_bins_json(d);
  add_fits(out, d, o);
  out["swebrec"] = swebrec_json(mpf);
  out["estimators"] = fragment_estimators(d, x_mm, volumes_m3, sizes, grain_mm);
  return out;
}

nlohmann::json fit_sieve_text(const std::string& csv, const FitOptions& o) {
  check_law(o.law);
  std::vector<SieveRow> dropped;
  const auto rows = drop_rows(parse_sieve_csv(csv), o.drop_rows_mm, dropped);
  const NsData d = sieve_to_ns(rows, o.x_min_mm);
  nlohmann::json out;
  out["kind"] = "sieve";
  out["sieve"] = {{"n_meshes", rows.size()}, {"x_min_mm", d.x_min_mm}, {"warnings", d.warnings},
                  {"dropped_rows", rows_json(dropped)}};
  nlohmann::json nm = nlohmann::json::array();
  for (const auto& s : d.suspect_rows)
    nm.push_back({{"row", s.line}, {"mesh_mm", s.mesh_mm}, {"mpf_percent", s.mpf_percent},
                  {"previous_row", s.prev_line}, {"previous_mesh_mm", s.prev_mesh_mm},
                  {"previous_mpf_percent", s.prev_mpf_percent}});
  out["sieve"]["non_monotone_rows"] = nm;
  out["n_s"] = ns_json(d);
  out["n_s_bins"] = ns_bins_json(d);
  std::vector<std::pair<double, double>> mpf;
  for (const auto& r : rows) mpf.emplace_back(r.mesh_mm, r.mpf_percent / 100);
  out["mpf"] = mpf_json(mpf);
  if (d.points.size() < 2)
    throw InputError("mpf_percent", "MPF increases in fewer than 2 sieve bins; nothing to fit");
  add_fits(out, d, o);
  out["swebrec"] = swebrec_json(mpf);
  // The fines regression runs over the fine region of the region analysis (its s range).
  const auto& fine = out["regions"]["fine"];
  const std::pair<double, double> fines_s =
      fine.contains("s_range") && fine["s_range"].is_array() && fine["s_range"][0].is_number() &&
              fine["s_range"][1].is_number()
          ? std::pair<double, double>{fine["s_range"][0].get<double>(), fine["s_range"][1].get<double>()}
          : std::pair<double, double>{d.points.front().s, d.points.back().s};
  out["estimators"] = sieve_estimators(d, fines_s, mpf);
  return out;
}

nlohmann::json fit_ns_json(const nlohmann::json& n_s, const FitOptions& o) {
  check_law(o.law);
  if (!n_s.is_array() || n_s.size() < 2)
    throw InputError("n_s", "n_s must be an array of ≥ 2 [s, n] pairs");
  NsData d;
  d.source = "n_s";
  for (std::size_t i = 0; i < n_s.size(); ++i) {
    const auto& e = n_s[i];
    const std::string at = "n_s/" + std::to_string(i);
    if (!e.is_array() || e.size() != 2 || !e[0].is_number() || !e[1].is_number())
      throw InputError(at, at + ": expected [s, n] with two numbers");
    NsPoint p;
    p.s = e[0].get<double>();
    p.n = e[1].get<double>();
    if (!(std::isfinite(p.s) && p.s > 0 && std::isfinite(p.n) && p.n > 0))
      throw InputError(at, at + ": s and n must be finite and > 0");
    if (!d.points.empty() && p.s <= d.points.back().s)
      throw InputError(at, at + ": s must be strictly ascending");
    d.points.push_back(p);
  }
  // Bin edges at geometric mid-points between neighbours (in s: there is no length scale).
  const std::size_t N = d.points.size();
  for (std::size_t i = 0; i < N; ++i) {
    auto& p = d.points[i];
    p.s_lo = i ? std::sqrt(p.s * d.points[i - 1].s) : p.s * p.s / std::sqrt(p.s * d.points[1].s);
    p.s_hi = i + 1 < N ? std::sqrt(p.s * d.points[i + 1].s)
                       : p.s * p.s / std::sqrt(p.s * d.points[N - 2].s);
    p.x_lo_mm = p.s_lo;
    p.x_hi_mm = p.s_hi;
  }
  nlohmann::json out;
  out["kind"] = "n_s";
  out["n_s"] = n_s;
  add_fits(out, d, o);
  return out;
}

}  // namespace brisance::analysis
