#include "engine/analysis/fit_cli.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "engine/analysis/fit_api.h"
#include "engine/analysis/fit_options.h"
#include "engine/analysis/plot_file.h"
#include "engine/common/error.h"

namespace brisance::analysis {

const char* const kFitHelp = R"(usage: brisance fit FILE.csv --kind sieve|fragments [--fine LO:HI] [--inter LO:HI]
                    [--regions 1|2|3] [--table-e LO:HI|none] [--drop-row MM]... [--x-min MM]
                    [--law auto|eq3_1|eq3_2|none] [--json] [--plot FILE.svg|FILE.png]

Fragment size analysis of sieving data or a fragment list (FILE '-' reads stdin).
  --kind sieve      CSV 'mesh_mm,mpf_percent', ascending meshes, MPF in percent (Paper IV
                    Appendix A: s = (x/x_min)^3, n = x_min^3 MPF'(x)/(3 x^2 s), first bin
                    [0, x_min] at x_min/2, bins with no MPF increase dropped).
  --kind fragments  CSV 'particles,volume_m3', one fragment per row (n(s): exact counts for
                    s <= 10, 10 logarithmic bins per decade above, sparse bins merged).
  --fine LO:HI, --inter LO:HI
                    region windows as bin edges in mm (a point is used when its whole bin lies
                    inside). Give one to fix that region and search the other, both to fix
                    both, neither to search both.
                    Search (sieve data), the thesis's criteria: every break between two points
                    is a candidate; from it each region grows one point at a time while the
                    next point lies inside the 95 % prediction interval of the region's line
                    (what lies beyond is the under-resolved head and the boulders); the
                    Napier-Munn tests compare the two lines; a break needs a significant
                    gradient change to crushing fines (exponent > 2, a kink) or a significant
                    offset downwards (p < 0.05); the most significant break ending the fine
                    region inside the Table E limits wins, others only when none is there.
                    The candidates and why each lost are in regions.auto (--json).
                    Search (fragment lists): a segmented regression in log-log space (minimum
                    BIC) with a Chow F-test of the break.
  --regions N       1: one power law (the longest straight range); 2 (default): fine and
                    intermediate; 3: also the boulders above the intermediate region.
  --table-e LO:HI   sieve data: where an automatic break may end the fine region first
                    (mm; default 0.25:2, the thesis's Table E range), or 'none'.
  --drop-row MM     sieve data: leave out the row with this mesh (repeatable), e.g. a
                    transcription error; echoed in sieve.dropped_rows. A row whose MPF is below
                    the row before it is a warning when the fitted windows do not use the bins
                    next to it (they are then left out of the regions and the law fit), and an
                    error naming the row when a given window does.
  --x-min MM        sieve data: smallest mesh to use (smaller meshes dropped).
  --law L           auto (default: every variant of Eq. 3.1 and 3.2, chosen by AICc), eq3_1,
                    eq3_2, or none.
  --json            print the analysis object (fit, regions, estimators, n_s, mpf, swebrec)
                    as JSON.
Also printed: the thesis's own estimators (estimators in --json): Paper IV's fines regression
ln n = ln C1 − α ln s − s/s_f (unweighted and with weights 1/√(ln s); fragments: 1 <= s <= 100,
sieve: the fine region), Paper III's Eq. 3 fit of the MPF (crushing, branching-merging and
boulder mass fractions, r_max) and, for fragments, Paper II's slope of n(s) over 1 <= s <= 100.
  --plot FILE       write the log-log n(s) and MPF plot (FILE.svg, or FILE.png via rsvg-convert).
Region ln C uses the Appendix A prefactor C = 1 (the thesis's ln C is this + ln 1e5).
Exit status: 0 ok, 2 bad input.
)";

namespace {

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

// `--table-e` → `table_e`, the name set_fit_option knows.
std::string cli_option_name(const std::string& flag) {
  std::string n = flag.substr(2);
  for (char& c : n)
    if (c == '-') c = '_';
  return n;
}

std::string fmt(const nlohmann::json& v, int prec = 4) {
  if (!v.is_number()) return "-";
  std::ostringstream o;
  o << std::setprecision(prec) << v.get<double>();
  return o.str();
}

/// The thesis's estimators (engine/analysis/estimators.h), one line each.
void print_estimators(const nlohmann::json& e, std::ostream& out) {
  out << "\nThesis estimators:\n";
  auto failed = [&](const nlohmann::json& j) {
    if (j.value("status", "") == "ok") return false;
    out << "failed (" << j.value("reason", "") << ")\n";
    return true;
  };
  if (e.contains("fines_regression")) {
    for (const auto* j : {&e["fines_regression"], &e["fines_regression"]["weighted"]}) {
      out << "  fines regression (Paper IV Table IV, " << j->value("weighting", "") << "): ";
      if (failed(*j)) continue;
      out << "alpha " << fmt((*j)["alpha"]) << " ± " << fmt((*j)["alpha_err"], 2) << ", s_f "
          << fmt((*j)["s_f"]) << " ± " << fmt((*j)["s_f_err"], 2) << ", s " << fmt((*j)["s_range"][0])
          << "–" << fmt((*j)["s_range"][1]) << "\n";
    }
  }
  if (e.contains("mpf_eq3")) {
    const auto& m = e["mpf_eq3"];
    out << "  MPF Eq. 3 (Paper III Table 2): ";
    if (!failed(m))
      out << "crushing " << fmt(m["crushing"], 3) << ", branching-merging "
          << fmt(m["branching_merging"], 3) << " (< 10 particles " << fmt(m["branching_merging_lt10"], 3)
          << "), boulders " << fmt(m["boulders"], 3) << ", r_max " << fmt(m["r_max_mm"]) << " mm\n";
  }
  if (e.contains("crushing_slope")) {
    const auto& c = e["crushing_slope"];
    out << "  crushing slope (Paper II, 1 <= s <= 100): ";
    if (!failed(c)) out << "beta " << fmt(c["beta"]) << " ± " << fmt(c["beta_err"], 2) << "\n";
  }
}

void print_table(const nlohmann::json& a, const std::string& file, const std::string& kind,
                 std::ostream& out) {
  const auto& n_s = a.contains("fragments") ? a["fragments"]["n_s"] : a["n_s"];
  out << "brisance fit " << file << " (" << kind << ", " << n_s.size() << " n(s) points)\n\n";
  const auto& r = a["regions"];
  out << "Regions (" << r.value("method", "") << ")   slope      ±err    lnC      n   R²       window mm\n";
  for (const char* name : {"fine", "intermediate", "boulders"}) {
    if (!r.contains(name)) continue;
    const auto& g = r[name];
    out << "  " << std::left << std::setw(13) << name << std::right;
    if (g.value("status", "") != "ok") {
      out << "  " << g.value("status", "") << ": " << g.value("reason", "") << "\n";
      continue;
    }
    out << std::setw(9) << fmt(g["slope"]) << std::setw(9) << fmt(g["slope_err"], 2)
        << std::setw(9) << fmt(g["lnC"]) << std::setw(4) << g["n_points"].get<int>()
        << std::setw(9) << fmt(g["r2"]) << "   [" << fmt(g["window_mm"][0]) << ", "
        << fmt(g["window_mm"][1]) << "]\n";
  }
  if (r.contains("auto")) {
    const auto& au = r["auto"];
    if (au.contains("break_mm"))
      out << "  break at " << fmt(au["break_mm"]) << " mm (" << au.value("break_kind", "")
          << ", p " << fmt(r.value("break_p", nlohmann::json()), 3) << "), "
          << au["candidates"].size() << " candidates (--json: regions.auto)\n";
    if (au.contains("fine_start")) out << "  fine starts: " << au["fine_start"].get<std::string>() << "\n";
    if (au.contains("region_ends")) out << "  region ends " << au["region_ends"].get<std::string>() << "\n";
    if (au.contains("intermediate_end"))
      out << "  intermediate ends: " << au["intermediate_end"].get<std::string>() << "\n";
  }
  if (a.contains("sieve") && !a["sieve"]["dropped_rows"].empty()) {
    out << "  dropped rows:";
    for (const auto& d : a["sieve"]["dropped_rows"])
      out << " " << fmt(d["mesh_mm"]) << " mm (row " << d["row"].get<int>() << ")";
    out << "\n";
  }
  const auto& c = r["comparison"];
  if (c.value("status", "") == "ok") {
    out << "\nComparison (Napier-Munn)   F        p\n";
    out << "  residual variance  " << std::setw(9) << fmt(c["F_resvar"]) << std::setw(11)
        << fmt(c["p_resvar"], 3) << "\n";
    out << "  gradient           " << std::setw(9) << fmt(c["F_grad"]) << std::setw(11)
        << fmt(c["p_grad"], 3) << "\n";
    out << "  intercept (offset) " << std::setw(9) << fmt(c["F_int"]) << std::setw(11)
        << fmt(c["p_int"], 3) << "\n";
  }
  const auto& f = a["fit"];
  out << "\nLaw fit: ";
  if (f.value("status", "") != "ok") {
    out << f.value("status", "") << " (" << f.value("reason", "") << ")\n";
  } else {
    out << f.value("variant", "") << "  AICc " << fmt(f["aicc"]) << "  R² " << fmt(f["r2"])
        << (f.value("converged", false) ? "  converged" : "  NOT converged") << "\n";
    for (const char* p : {"alpha", "beta", "s_f", "s_i", "s_b"})
      if (!f[p].is_null())
        out << "  " << std::left << std::setw(6) << p << std::right << " = " << fmt(f[p])
            << " ± " << fmt(f[std::string(p) + "_err"], 2) << "\n";
    const auto& m = f["mass_fractions"];
    out << "  mass fractions: crushing " << fmt(m["crushing"], 3) << ", branching-merging "
        << fmt(m["branching_merging"], 3) << ", boulders " << fmt(m["boulders"], 3) << "\n";
  }
  if (a.contains("swebrec")) {
    for (const char* k : {"three_parameter", "five_parameter"}) {
      const auto& s = a["swebrec"][k];
      out << "Swebrec " << (k[0] == 't' ? "3" : "5") << "-par: ";
      if (s.value("status", "") != "ok") {
        out << "failed (" << s.value("reason", "") << ")\n";
        continue;
      }
      out << "x50 " << fmt(s["x50_mm"]) << " mm, x_max " << fmt(s["x_max_mm"]) << " mm, b "
          << fmt(s["b"]);
      if (s.contains("a")) out << ", a " << fmt(s["a"]) << ", c " << fmt(s["c"]);
      out << ", R² " << fmt(s["r2"]) << "\n";
    }
  }
  if (a.contains("estimators")) print_estimators(a["estimators"], out);
  std::vector<std::string> w;
  for (const auto* src : {&r["warnings"], &f["warnings"]})
    if (src->is_array())
      for (const auto& s : *src) w.push_back(s.get<std::string>());
  if (!w.empty()) {
    out << "\nwarnings:\n";
    for (const auto& s : w) out << "  - " << s << "\n";
  }
}

}  // namespace

void parse_fragment_csv(const std::string& text, std::vector<std::uint64_t>& particles,
                        std::vector<double>& volume) {
  std::istringstream in(text);
  std::string line;
  int ln = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++ln;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto c = t.find(',');
    const std::string at = "row " + std::to_string(ln);
    if (!header) {
      if (c == std::string::npos || trim(t.substr(0, c)) != "particles" ||
          trim(t.substr(c + 1)) != "volume_m3")
        throw InputError(at, at + ": header must be 'particles,volume_m3'");
      header = true;
      continue;
    }
    if (c == std::string::npos || t.find(',', c + 1) != std::string::npos)
      throw InputError(at, at + ": expected 2 fields 'particles,volume_m3'");
    const std::string ps = trim(t.substr(0, c)), vs = trim(t.substr(c + 1));
    char* end = nullptr;
    const unsigned long long p = std::strtoull(ps.c_str(), &end, 10);
    if (ps.empty() || ps[0] == '-' || end != ps.c_str() + ps.size() || p == 0)
      throw InputError(at + "/particles", at + ", particles: '" + ps.substr(0, 40) +
                                              "' is not an integer ≥ 1");
    end = nullptr;
    const double v = std::strtod(vs.c_str(), &end);
    if (vs.empty() || end != vs.c_str() + vs.size() || !std::isfinite(v) || !(v > 0))
      throw InputError(at + "/volume_m3", at + ", volume_m3: '" + vs.substr(0, 40) +
                                              "' is not a finite number > 0");
    particles.push_back(p);
    volume.push_back(v);
  }
  if (!header) throw InputError("row 1", "fragment file is empty (need header 'particles,volume_m3')");
  if (particles.empty()) throw InputError("row 2", "fragment file has no data rows");
}

int run_fit_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    std::string file, kind, plot;
    bool json = false;
    FitOptions o;
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= args.size()) throw InputError(a, a + " needs a value");
        return args[++i];
      };
      if (a == "--help" || a == "-h") {
        out << kFitHelp;
        return 0;
      } else if (a == "--kind") {
        kind = value();
      } else if (a == "--json") {
        json = true;
      } else if (a == "--plot") {
        plot = value();
      } else if (a.rfind("--", 0) == 0 && a.find('_') == std::string::npos &&
                 is_fit_option(cli_option_name(a))) {
        set_fit_option(o, cli_option_name(a), value(), a);
      } else if (a.size() > 1 && a[0] == '-' && a != "-") {
        throw InputError(a, "unknown option " + a + " (see brisance fit --help)");
      } else if (file.empty()) {
        file = a;
      } else {
        throw InputError(a, "unexpected argument '" + a + "': only one FILE.csv");
      }
    }
    if (file.empty()) throw InputError("FILE", "missing FILE.csv (see brisance fit --help)");
    if (kind != "sieve" && kind != "fragments")
      throw InputError("--kind", kind.empty() ? "--kind sieve|fragments is required"
                                              : "--kind '" + kind + "': allowed sieve, fragments");
    std::string text;
    {
      std::ostringstream ss;
      if (file == "-") {
        ss << std::cin.rdbuf();
      } else {
        std::ifstream in(file, std::ios::binary);
        if (!in) throw InputError("FILE", "cannot read '" + file + "'");
        ss << in.rdbuf();
      }
      text = ss.str();
    }
    nlohmann::json a;
    if (kind == "sieve") {
      a = fit_sieve_text(text, o);
    } else {
      if (o.x_min_mm) throw InputError("--x-min", "--x-min applies to --kind sieve only");
      if (!o.drop_rows_mm.empty())
        throw InputError("--drop-row", "--drop-row applies to --kind sieve only");
      std::vector<std::uint64_t> p;
      std::vector<double> v;
      parse_fragment_csv(text, p, v);
      a = analyze_fragments(p, v, o);
    }
    if (!plot.empty()) write_plot(plot, plot_svg(a), "--plot");
    if (json) {
      out << a.dump(2) << "\n";
    } else {
      print_table(a, file, kind, out);
    }
    return 0;
  } catch (const InputError& e) {
    err << "brisance fit: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace brisance::analysis
