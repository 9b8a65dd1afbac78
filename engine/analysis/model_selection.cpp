#include "engine/analysis/model_selection.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/analysis/json_util.h"
#include "engine/common/error.h"

namespace brisance::analysis {
namespace {

std::string g4(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

// Eq. 3.1 is defined by crushing fines next to branching-merging intermediates, so its
// variants keep the intermediate term; a lone power law (with or without boulders) is the
// Eq. 3.2 fines term with s_f beyond the data, as in Paper IV Table IV.
std::vector<LawSpec> variants(Law law) {
  if (law == Law::eq3_1) return {{law, true, true}, {law, true, false}};
  return {{law, true, true}, {law, true, false}, {law, false, true}, {law, false, false}};
}

}  // namespace

int select_variant(const std::vector<SelectionCandidate>& c) {
  // Lowest AICc among converged fits (any fit when none converged); then parsimony: the fewest
  // parameters among the fits within ΔAICc ≤ 2 of it ("model no more than the data need").
  int best = -1;
  bool any_converged = false;
  for (const auto& x : c) any_converged |= x.admissible && x.converged;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!c[i].admissible || (any_converged && !c[i].converged)) continue;
    if (best < 0 || c[i].aicc < c[best].aicc) best = static_cast<int>(i);
  }
  if (best >= 0) {
    const double a_min = c[best].aicc;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (!c[i].admissible || (any_converged && !c[i].converged)) continue;
      if (c[i].aicc <= a_min + 2 && c[i].n_params < c[best].n_params) best = static_cast<int>(i);
    }
  }
  return best;
}

Seeds seeds_from_regions(const NsData& d, const RegionAnalysis& ra) {
  Seeds s;
  if (d.points.empty()) return s;
  s.s_max = d.points.back().s;
  s.ln_n_at_max = std::log(d.points.back().n);
  std::vector<double> x, y;
  for (const auto& p : d.points) {
    x.push_back(std::log(p.s));
    y.push_back(std::log(p.n));
  }
  const LineFit all = fit_line(x, y);
  s.alpha = all.ok ? -all.slope : 5.0 / 3;
  s.lnC_fine = s.lnC_inter = all.ok ? all.intercept : y.front();
  s.s_break = d.points[d.points.size() / 3].s;
  s.s_inter_end = d.points[(2 * d.points.size()) / 3].s;
  if (ra.intermediate.ok) {
    s.alpha = -ra.intermediate.line.slope;
    s.lnC_inter = ra.intermediate.line.intercept;
    s.s_inter_end = d.points[ra.intermediate.points.back()].s_hi;
  }
  if (ra.fine.ok) {
    s.beta = -ra.fine.line.slope;
    s.lnC_fine = ra.fine.line.intercept;
    s.s_break = d.points[ra.fine.points.back()].s_hi;
    if (!ra.intermediate.ok) {
      s.alpha = -ra.fine.line.slope;
      s.lnC_inter = s.lnC_fine - 2;
    }
  }
  if (!(s.alpha > 0.5 && s.alpha < 4)) s.alpha = 5.0 / 3;
  if (!(s.beta > 0.5 && s.beta < 5)) s.beta = 2.2;
  if (!(s.s_break > 0)) s.s_break = 10;
  if (!(s.s_inter_end > s.s_break)) s.s_inter_end = s.s_break * 10;
  return s;
}

nlohmann::json fit_and_select(const NsData& d, const std::string& law,
                              const RegionAnalysis& ra) {
  nlohmann::json j;
  if (law == "none") {
    j["status"] = "skipped";
    j["reason"] = "fit law 'none' requested";
    j["selected"] = nullptr;
    j["converged"] = false;
    j["warnings"] = nlohmann::json::array();
    return j;
  }
  std::vector<LawSpec> specs;
  if (law == "auto" || law == "eq3_1") {
    auto v = variants(Law::eq3_1);
    specs.insert(specs.end(), v.begin(), v.end());
  }
  if (law == "auto" || law == "eq3_2") {
    auto v = variants(Law::eq3_2);
    specs.insert(specs.end(), v.begin(), v.end());
  }
  if (specs.empty())
    throw InputError("analysis/fit", "fit law '" + law + "': allowed auto, eq3_1, eq3_2, none");

  const Seeds seeds = seeds_from_regions(d, ra);
  std::vector<LawFit> fits;
  for (const auto& sp : specs) fits.push_back(fit_law(d, sp, seeds));

  nlohmann::json cand = nlohmann::json::array();
  std::vector<bool> admissible(fits.size(), false);
  int best = -1;
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const auto& f = fits[i];
    cand.push_back({{"law", law_name(f.spec.law)},
                    {"variant", spec_name(f.spec)},
                    {"n_params", f.n_params},
                    {"converged", f.converged},
                    {"aicc", finite_or_null(f.aicc)},
                    {"r2", finite_or_null(f.r2)},
                    {"status", f.status_text}});
    if (std::isfinite(f.beta_minus_alpha)) {
      cand.back()["beta_minus_alpha"] = f.beta_minus_alpha;
      cand.back()["beta_minus_alpha_err"] = finite_or_null(f.beta_minus_alpha_err);
    }
    if (!f.usable || !std::isfinite(f.aicc)) continue;
    // α = (2D − 1)/D ≥ 1 for any dimension D ≥ 1: a smaller branching-merging exponent means
    // the term is describing something else (usually the onset of the boulders).
    if (law == "auto" && std::isfinite(f.params.alpha) && !(f.params.alpha >= 1)) {
      cand.back()["excluded"] = "alpha < 1 is not a branching-merging exponent";
      continue;
    }
    // Crushing is identified only when the fines are significantly steeper than the
    // intermediates (β − α > 2σ); otherwise Eq. 3.1 only restates the Eq. 3.2 picture.
    if (f.spec.law == Law::eq3_1 && law == "auto" &&
        !(f.beta_minus_alpha > 2 * f.beta_minus_alpha_err)) {
      cand.back()["excluded"] = "beta - alpha not significantly > 0";
      continue;
    }
    // ... and when the crushing term actually owns the fines: it must cross over to the
    // intermediate term inside the data, below the intermediate cut-off.
    if (f.spec.law == Law::eq3_1 && law == "auto") {
      const double s_x =
          std::exp((f.params.lnC1 - f.params.lnC2) / (f.params.beta - f.params.alpha));
      cand.back()["crossover_s"] = finite_or_null(s_x);
      if (!(s_x > d.points.front().s && s_x < std::min(f.params.s_i, d.points.back().s))) {
        cand.back()["excluded"] = "crushing/intermediate cross-over outside the data";
        continue;
      }
    }
    // A boulder term is identified only where it carries the distribution: it must exceed
    // the other terms together at one data point at least.
    if (f.spec.boulders) {
      bool owns = false;
      for (const auto& pt : d.points) {
        const TermLogs t = term_logs(f.spec, f.params, pt.s);
        const double others = TermLogs{t.fines, t.intermediate, -INFINITY}.total();
        if (t.boulders > others) {
          owns = true;
          break;
        }
      }
      if (!owns) {
        cand.back()["excluded"] = "boulder term never dominates n(s) in the data";
        continue;
      }
    }
    admissible[i] = true;
  }
  std::vector<SelectionCandidate> ranked;
  for (std::size_t i = 0; i < fits.size(); ++i)
    ranked.push_back({fits[i].aicc, fits[i].n_params, admissible[i], fits[i].converged});
  best = select_variant(ranked);
  j["candidates"] = cand;
  std::vector<std::string> warn;
  if (best < 0) {
    std::string why = fits.empty() ? "no candidate" : fits.front().status_text;
    j["status"] = "failed";
    j["reason"] = "no law variant could be fitted: " + why;
    j["selected"] = nullptr;
    j["converged"] = false;
    j["n_points"] = d.points.size();
    j["warnings"] = nlohmann::json::array({j["reason"]});
    return j;
  }
  const LawFit& f = fits[best];
  const LawParams& p = f.params;
  const LawParams& e = f.errors;
  j["status"] = "ok";
  j["selected"] = law_name(f.spec.law);
  j["variant"] = spec_name(f.spec);
  nlohmann::json terms = nlohmann::json::array();
  terms.push_back(f.spec.law == Law::eq3_1 ? "crushing" : "fines_branching_merging");
  if (f.spec.intermediate) terms.push_back("intermediate");
  if (f.spec.boulders) terms.push_back("boulders");
  j["terms"] = terms;
  auto put = [&](const char* name, double v, double err) {
    j[name] = finite_or_null(v);
    j[std::string(name) + "_err"] = std::isfinite(v) ? finite_or_null(err) : nlohmann::json();
  };
  put("alpha", p.alpha, e.alpha);
  put("beta", p.beta, e.beta);
  put("s_f", p.s_f, e.s_f);
  put("s_i", p.s_i, e.s_i);
  put("s_b", p.s_b, e.s_b);
  put("lnC1", p.lnC1, e.lnC1);
  put("lnC2", p.lnC2, e.lnC2);
  put("lnC3", p.lnC3, e.lnC3);
  j["r2"] = finite_or_null(f.r2);
  j["adj_r2"] = finite_or_null(f.adj_r2);
  j["residual_sd"] = finite_or_null(f.residual_sd);
  j["aicc"] = finite_or_null(f.aicc);
  j["converged"] = f.converged;
  j["lm_status"] = f.status_text;
  j["n_points"] = f.n_points;
  j["n_params"] = f.n_params;
  j["n_starts"] = f.n_starts;
  if (f.correlation.size() > 0) {
    nlohmann::json m = nlohmann::json::array();
    for (int r = 0; r < f.correlation.rows(); ++r) {
      nlohmann::json row = nlohmann::json::array();
      for (int c = 0; c < f.correlation.cols(); ++c) row.push_back(finite_or_null(f.correlation(r, c)));
      m.push_back(row);
    }
    j["correlation"] = {{"names", f.param_names}, {"matrix", m}};
  } else {
    j["correlation"] = nullptr;
  }

  // Warnings: what was dropped, what is not identifiable.
  warn.insert(warn.end(), f.warnings.begin(), f.warnings.end());
  if (!f.converged) warn.push_back("fit did not converge: " + f.status_text);
  double second = INFINITY;
  for (std::size_t i = 0; i < fits.size(); ++i)
    if (static_cast<int>(i) != best && admissible[i])
      second = std::min(second, fits[i].aicc);
  if (std::isfinite(second))
    j["delta_aicc_next"] = second - f.aicc;
  if (!f.spec.boulders)
    warn.push_back("boulder term not supported by the data (AICc): s_b omitted");
  if (!f.spec.intermediate)
    warn.push_back("intermediate term not supported by the data (AICc): s_i omitted");
  const double s_max = d.points.back().s_hi > 0 ? d.points.back().s_hi : d.points.back().s;
  if (std::isfinite(p.s_f) && p.s_f > s_max)
    warn.push_back("s_f = " + g4(p.s_f) + " lies beyond the largest size in the data (s = " +
                   g4(s_max) + "): the fines cut-off is not identifiable");
  if (std::isfinite(p.s_i) && p.s_i > s_max)
    warn.push_back("s_i = " + g4(p.s_i) + " lies beyond the largest size in the data (s = " +
                   g4(s_max) + "): the intermediate cut-off is not identifiable");
  for (const auto& [name, v, err] :
       {std::tuple<const char*, double, double>{"alpha", p.alpha, e.alpha},
        {"beta", p.beta, e.beta},
        {"s_f", p.s_f, e.s_f},
        {"s_i", p.s_i, e.s_i},
        {"s_b", p.s_b, e.s_b}}) {
    if (!std::isfinite(v)) continue;
    if (!std::isfinite(err))
      warn.push_back(std::string(name) + ": standard error not available (not identifiable)");
    else if (err > std::abs(v))
      warn.push_back(std::string(name) + " = " + g4(v) + " ± " + g4(err) +
                     ": poorly determined (standard error exceeds the value)");
  }
  j["warnings"] = warn;

  // Mass fractions over the data range (Paper II Eq. 2 / Paper III Table 2).
  const double s_lo = d.points.front().s_lo > 0 ? d.points.front().s_lo : d.points.front().s;
  const MassFractions mf = mass_fractions(f.spec, p, s_lo, s_max);
  nlohmann::json m;
  m["range_s"] = {s_lo, s_max};
  if (f.spec.law == Law::eq3_1) {
    m["crushing"] = finite_or_null(mf.fines);
    m["branching_merging"] = finite_or_null(f.spec.intermediate ? mf.intermediate : 0.0);
  } else {
    m["crushing"] = 0.0;
    m["fines_branching_merging"] = finite_or_null(mf.fines);
    m["branching_merging"] =
        finite_or_null(mf.fines + (f.spec.intermediate ? mf.intermediate : 0.0));
  }
  m["intermediate"] = f.spec.intermediate ? finite_or_null(mf.intermediate) : nlohmann::json();
  m["boulders"] = finite_or_null(f.spec.boulders ? mf.boulders : 0.0);
  j["mass_fractions"] = m;
  return j;
}

}  // namespace brisance::analysis
