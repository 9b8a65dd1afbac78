// The fragment size plots: n(s) on log–log axes with the data, the fitted law, each of its terms
// and the region regressions; MPF(x) with the Swebrec fits. Titles, definitions and units on
// every axis, so a plot makes sense away from the run that made it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/analysis/fragment_plots.h"

#include "engine/analysis/fit_api.h"
#include "engine/analysis/laws.h"
#include "engine/analysis/svg_chart.h"

namespace brisance::analysis {
namespace {

using json = nlohmann::json;

double jnum(const json& j, const char* k) { return j.contains(k) && j[k].is_number() ? j[k].get<double>() : NAN; }

std::string fixed(double v, int digits = 3) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

/// "name = v ± e" for a fitted parameter, or "" when it is not in the fit.
std::string param(const json& fit, const char* key, const char* symbol) {
  const double v = jnum(fit, key);
  if (!std::isfinite(v)) return "";
  const double e = jnum(fit, (std::string(key) + "_err").c_str());
  return std::string(symbol) + " = " + fixed(v) + (std::isfinite(e) ? " ± " + fixed(e, 2) : "");
}

std::string join(std::initializer_list<std::string> parts) {
  std::string out;
  for (const auto& p : parts) {
    if (p.empty()) continue;
    if (!out.empty()) out += ", ";
    out += p;
  }
  return out;
}

const json& pairs_at(const json& a, const char* key) {
  static const json none = json::array();
  if (a.contains(key) && a[key].is_array()) return a[key];
  if (a.contains("fragments") && a["fragments"].contains(key) && a["fragments"][key].is_array())
    return a["fragments"][key];
  return none;
}

ChartSeries points_of(const json& pairs, const std::string& label) {
  ChartSeries s{label, {}, {}, ChartSeries::Style::points, "#1f4e9c"};
  for (const auto& e : pairs)
    if (e.is_array() && e.size() == 2 && e[0].is_number() && e[1].is_number()) {
      s.x.push_back(e[0].get<double>());
      s.y.push_back(e[1].get<double>());
    }
  return s;
}

void add_law(ChartPanel& p, const json& fit, double s_lo, double s_hi) {
  LawSpec spec;
  spec.law = fit.value("selected", "eq3_2") == "eq3_1" ? Law::eq3_1 : Law::eq3_2;
  spec.intermediate = std::isfinite(jnum(fit, "s_i"));
  spec.boulders = std::isfinite(jnum(fit, "s_b"));
  LawParams lp;
  lp.lnC1 = jnum(fit, "lnC1");
  lp.lnC2 = jnum(fit, "lnC2");
  lp.lnC3 = jnum(fit, "lnC3");
  lp.alpha = jnum(fit, "alpha");
  lp.beta = jnum(fit, "beta");
  lp.s_f = jnum(fit, "s_f");
  lp.s_i = jnum(fit, "s_i");
  lp.s_b = jnum(fit, "s_b");
  const bool crushing = spec.law == Law::eq3_1;
  ChartSeries total{"fit " + fit.value("variant", std::string("")), {}, {}, ChartSeries::Style::line, "black"};
  ChartSeries fines{crushing ? "crushing: C₁ s^−β (" + param(fit, "beta", "β") + ")"
                             : "fines, branching–merging: C₁ s^−α e^(−s/s_f) (" + param(fit, "s_f", "s_f") + ")",
                    {}, {}, ChartSeries::Style::dashed, "#d08000"};
  ChartSeries inter{"intermediate: C₂ s^−α e^(−s/s_i) (" + param(fit, "s_i", "s_i") + ")",
                    {}, {}, ChartSeries::Style::dashed, "#008040"};
  ChartSeries boulders{"boulders: C₃ e^(−s/s_b) (" + param(fit, "s_b", "s_b") + ")",
                       {}, {}, ChartSeries::Style::dashed, "#a00060"};
  const double l0 = std::log10(s_lo), l1 = std::log10(s_hi);
  for (int k = 0; k <= 400; ++k) {
    const double s = std::pow(10.0, l0 + (l1 - l0) * k / 400.0);
    const TermLogs t = term_logs(spec, lp, s);
    for (auto* series : {&total, &fines, &inter, &boulders}) series->x.push_back(s);
    total.y.push_back(std::exp(t.total()));
    fines.y.push_back(std::exp(t.fines));
    inter.y.push_back(std::exp(t.intermediate));
    boulders.y.push_back(std::exp(t.boulders));
  }
  p.series.push_back(fines);
  if (spec.intermediate) p.series.push_back(inter);
  if (spec.boulders) p.series.push_back(boulders);
  p.series.push_back(total);
  p.notes.push_back(join({param(fit, "alpha", "α"), param(fit, "beta", "β")}));
  p.notes.push_back("R² = " + fixed(jnum(fit, "r2"), 4) + ", AICc = " + fixed(jnum(fit, "aicc"), 4));
}

void add_regions(ChartPanel& p, const json& regions) {
  const char* colours[] = {"#e03030", "#3090e0"};
  int row = 0;
  for (const char* name : {"fine", "intermediate"}) {
    if (!regions.contains(name) || regions[name].value("status", "") != "ok") continue;
    const json& r = regions[name];
    const double s0 = r["s_range"][0], s1 = r["s_range"][1], lnC = r["lnC"], slope = r["slope"];
    ChartSeries line{std::string(name) + " region: ln n = ln C + slope·ln s, slope = " + fixed(slope) +
                         (r.contains("slope_err") && r["slope_err"].is_number()
                              ? " ± " + fixed(r["slope_err"].get<double>(), 2)
                              : ""),
                     {}, {}, ChartSeries::Style::line, colours[row++]};
    for (int k = 0; k <= 20; ++k) {
      const double s = std::exp(std::log(s0) + (std::log(s1) - std::log(s0)) * k / 20.0);
      line.x.push_back(s);
      line.y.push_back(std::exp(lnC + slope * std::log(s)));
    }
    p.series.push_back(line);
  }
}

}  // namespace

ChartPanel ns_panel(const json& a) {
  const bool sieve = a.value("kind", "") == "sieve";
  ChartPanel p;
  p.title = sieve ? "Fragment size distribution n(s) from sieving" : "Fragment size distribution n(s)";
  p.definition = sieve ? "n(s) by the sieve transform: s = (x / x_min)³, n = x_min³ MPF′(x) / (3 x² s)"
                       : "n(s): number of fragments of s particles, per unit s (log bins: mean per integer s)";
  p.x = {sieve ? "fragment size s = (x / x_min)³ (dimensionless)" : "fragment size s (particles per fragment)", true};
  p.y = {sieve ? "n(s) (dimensionless)" : "n(s) (fragments per unit s)", true};
  ChartSeries data = points_of(pairs_at(a, "n_s"), sieve ? "sieving data" : "simulated fragments");
  if (data.x.empty()) {
    p.series.push_back(data);
    return p;
  }
  double lo = data.x.front(), hi = data.x.front();
  for (double s : data.x) {
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  p.series.push_back(data);
  const json fit = a.value("fit", json::object());
  if (fit.value("status", "") == "ok") add_law(p, fit, lo, hi);
  else p.notes.push_back("law fit: " + fit.value("status", std::string("not done")) + " " + fit.value("reason", std::string("")));
  add_regions(p, a.value("regions", json::object()));
  return p;
}

ChartPanel mpf_panel(const json& a) {
  ChartPanel p;
  p.title = "Mass passing fraction MPF(x)";
  p.definition = a.value("kind", "") == "sieve"
                     ? "MPF(x): mass fraction of the material passing the sieve of mesh x"
                     : "MPF(x): mass fraction of fragments whose volume-equivalent diameter is ≤ x";
  p.x = {"size x (mm)", true};
  p.y = {"MPF (mass fraction, 0–1)", false};
  p.series.push_back(points_of(pairs_at(a, "mpf"), a.value("kind", "") == "sieve" ? "sieving data" : "simulated fragments"));
  const json sw = a.value("swebrec", json::object());
  const char* colours[] = {"black", "#d08000"};
  int row = 0;
  for (const char* key : {"three_parameter", "five_parameter"}) {
    if (!sw.contains(key) || sw[key].value("status", "") != "ok") continue;
    const json& f = sw[key];
    const double x50 = f["x50_mm"], xmax = f["x_max_mm"], b = f["b"];
    const bool five = f.contains("a");
    const double aa = five ? f["a"].get<double>() : 1.0, c = f.contains("c") ? f["c"].get<double>() : 1.0;
    ChartSeries line{std::string("Swebrec ") + (five ? "5" : "3") + "-parameter: x50 = " + fixed(x50) +
                         " mm, x_max = " + fixed(xmax) + " mm, b = " + fixed(b),
                     {}, {}, ChartSeries::Style::line, colours[row++]};
    const auto& data = p.series.front().x;
    const double lo = data.empty() ? x50 / 100 : *std::min_element(data.begin(), data.end());
    for (int k = 0; k <= 300; ++k) {
      const double x = std::pow(10.0, std::log10(lo) + (std::log10(xmax) - std::log10(lo)) * k / 300.0);
      double P = 1;
      if (x < xmax) {
        double g = std::pow(std::log(xmax / x) / std::log(xmax / x50), b);
        if (five) g = aa * g + (1 - aa) * std::pow((xmax / x - 1) / (xmax / x50 - 1), c);
        P = 1 / (1 + g);
      }
      line.x.push_back(x);
      line.y.push_back(P);
    }
    p.series.push_back(line);
  }
  return p;
}

std::string plot_svg(const json& a) { return render_svg({ns_panel(a), mpf_panel(a)}); }

}  // namespace brisance::analysis
