// SVG written directly (no plotting dependency): left panel log–log n(s) with the data, the
// fitted law, its terms and the region lines; right panel MPF(x) with the Swebrec fits.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "engine/analysis/fit_api.h"
#include "engine/analysis/laws.h"

namespace brisance::analysis {
namespace {

struct Panel {
  double x0, y0, w, h;             // pixel box
  double lx0, lx1, ly0, ly1;       // data range (log10 for log axes)
  bool log_y = true;
  double px(double lx) const { return x0 + (lx - lx0) / (lx1 - lx0) * w; }
  double py(double ly) const { return y0 + h - (ly - ly0) / (ly1 - ly0) * h; }
};

std::string num(double v) {
  std::ostringstream o;
  o.precision(5);
  o << v;
  return o.str();
}

void axes(std::ostringstream& o, const Panel& p, const std::string& xl, const std::string& yl,
          bool log_y) {
  o << "<rect x='" << p.x0 << "' y='" << p.y0 << "' width='" << p.w << "' height='" << p.h
    << "' fill='none' stroke='black'/>\n";
  for (int d = static_cast<int>(std::ceil(p.lx0)); d <= std::floor(p.lx1); ++d) {
    const double X = p.px(d);
    o << "<line x1='" << X << "' y1='" << p.y0 + p.h << "' x2='" << X << "' y2='" << p.y0 + p.h - 5
      << "' stroke='black'/><text x='" << X << "' y='" << p.y0 + p.h + 16
      << "' font-size='11' text-anchor='middle'>1e" << d << "</text>\n";
  }
  if (log_y) {
    const int step = std::max(1, static_cast<int>((p.ly1 - p.ly0) / 8));
    for (int d = static_cast<int>(std::ceil(p.ly0)); d <= std::floor(p.ly1); d += step) {
      const double Y = p.py(d);
      o << "<line x1='" << p.x0 << "' y1='" << Y << "' x2='" << p.x0 + 5 << "' y2='" << Y
        << "' stroke='black'/><text x='" << p.x0 - 4 << "' y='" << Y + 4
        << "' font-size='11' text-anchor='end'>1e" << d << "</text>\n";
    }
  } else {
    for (int k = 0; k <= 4; ++k) {
      const double v = p.ly0 + (p.ly1 - p.ly0) * k / 4, Y = p.py(v);
      o << "<line x1='" << p.x0 << "' y1='" << Y << "' x2='" << p.x0 + 5 << "' y2='" << Y
        << "' stroke='black'/><text x='" << p.x0 - 4 << "' y='" << Y + 4
        << "' font-size='11' text-anchor='end'>" << num(v) << "</text>\n";
    }
  }
  o << "<text x='" << p.x0 + p.w / 2 << "' y='" << p.y0 + p.h + 34
    << "' font-size='13' text-anchor='middle'>" << xl << "</text>\n";
  o << "<text x='" << p.x0 - 48 << "' y='" << p.y0 + p.h / 2 << "' font-size='13' "
    << "text-anchor='middle' transform='rotate(-90 " << p.x0 - 48 << " " << p.y0 + p.h / 2
    << ")'>" << yl << "</text>\n";
}

// A polyline clipped to the panel's y range (points outside split the line).
void curve(std::ostringstream& o, const Panel& p, const std::vector<std::pair<double, double>>& pts,
           const std::string& style) {
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) o << "<polyline fill='none' " << style << " points='" << cur << "'/>\n";
    cur.clear();
  };
  for (const auto& [lx, ly] : pts) {
    if (!std::isfinite(ly) || ly < p.ly0 || ly > p.ly1) {
      flush();
      continue;
    }
    cur += num(p.px(lx)) + "," + num(p.py(ly)) + " ";
  }
  flush();
}

double jnum(const nlohmann::json& j, const char* k) {
  return j.contains(k) && j[k].is_number() ? j[k].get<double>() : NAN;
}

}  // namespace

std::string plot_svg(const nlohmann::json& a) {
  std::ostringstream o;
  const double W = 1000, H = 440;
  o << "<?xml version='1.0' encoding='UTF-8'?>\n<svg xmlns='http://www.w3.org/2000/svg' width='"
    << W << "' height='" << H << "' font-family='sans-serif'>\n<rect width='100%' height='100%' "
    << "fill='white'/>\n";
  // ---- n(s) panel
  const nlohmann::json ns = a.contains("n_s") ? a["n_s"] : nlohmann::json::array();
  std::vector<std::pair<double, double>> data;
  for (const auto& e : ns)
    if (e.is_array() && e.size() == 2 && e[0].is_number() && e[1].is_number() &&
        e[0].get<double>() > 0 && e[1].get<double>() > 0)
      data.emplace_back(std::log10(e[0].get<double>()), std::log10(e[1].get<double>()));
  if (!data.empty()) {
    double lx0 = data.front().first, lx1 = data.front().first, ly0 = data.front().second,
           ly1 = ly0;
    for (const auto& [x, y] : data) {
      lx0 = std::min(lx0, x);
      lx1 = std::max(lx1, x);
      ly0 = std::min(ly0, y);
      ly1 = std::max(ly1, y);
    }
    Panel p{80, 30, 380, 340, std::floor(lx0 - 0.2), std::ceil(lx1 + 0.2), std::floor(ly0 - 0.5),
            std::ceil(ly1 + 0.5)};
    axes(o, p, "s", "n(s)", true);
    for (const auto& [x, y] : data)
      o << "<circle cx='" << num(p.px(x)) << "' cy='" << num(p.py(y))
        << "' r='3' fill='none' stroke='#1f4e9c'/>\n";
    // Fitted law and its terms.
    const nlohmann::json fit = a.value("fit", nlohmann::json::object());
    if (fit.value("status", "") == "ok") {
      LawSpec spec;
      spec.law = fit.value("selected", "eq3_2") == "eq3_1" ? Law::eq3_1 : Law::eq3_2;
      spec.intermediate = !fit["s_i"].is_null();
      spec.boulders = !fit["s_b"].is_null();
      LawParams lp;
      lp.lnC1 = jnum(fit, "lnC1");
      lp.lnC2 = jnum(fit, "lnC2");
      lp.lnC3 = jnum(fit, "lnC3");
      lp.alpha = jnum(fit, "alpha");
      lp.beta = jnum(fit, "beta");
      lp.s_f = jnum(fit, "s_f");
      lp.s_i = jnum(fit, "s_i");
      lp.s_b = jnum(fit, "s_b");
      std::vector<std::pair<double, double>> tot, t1, t2, t3;
      for (int k = 0; k <= 400; ++k) {
        const double lx = p.lx0 + (p.lx1 - p.lx0) * k / 400.0;
        const TermLogs t = term_logs(spec, lp, std::pow(10.0, lx));
        const double c = 1 / std::log(10.0);
        tot.emplace_back(lx, t.total() * c);
        t1.emplace_back(lx, t.fines * c);
        t2.emplace_back(lx, t.intermediate * c);
        t3.emplace_back(lx, t.boulders * c);
      }
      curve(o, p, t1, "stroke='#d08000' stroke-dasharray='5,4'");
      curve(o, p, t2, "stroke='#008040' stroke-dasharray='5,4'");
      curve(o, p, t3, "stroke='#a00060' stroke-dasharray='5,4'");
      curve(o, p, tot, "stroke='black' stroke-width='1.5'");
      o << "<text x='" << p.x0 + 8 << "' y='" << p.y0 + 16 << "' font-size='12'>"
        << fit.value("variant", "") << "</text>\n";
    }
    // Region lines over their points.
    const nlohmann::json reg = a.value("regions", nlohmann::json::object());
    int row = 0;
    for (const char* name : {"fine", "intermediate"}) {
      if (!reg.contains(name) || reg[name].value("status", "") != "ok") continue;
      const auto& r = reg[name];
      const double s0 = r["s_range"][0], s1 = r["s_range"][1];
      const double lnC = r["lnC"], slope = r["slope"];
      std::vector<std::pair<double, double>> line;
      for (int k = 0; k <= 20; ++k) {
        const double ls = std::log(s0) + (std::log(s1) - std::log(s0)) * k / 20.0;
        line.emplace_back(ls / std::log(10.0), (lnC + slope * ls) / std::log(10.0));
      }
      const char* colour = row == 0 ? "#e03030" : "#3090e0";
      curve(o, p, line, std::string("stroke='") + colour + "' stroke-width='2' opacity='0.7'");
      o << "<text x='" << p.x0 + p.w - 8 << "' y='" << p.y0 + 16 + 15 * row
        << "' font-size='12' text-anchor='end' fill='" << colour << "'>" << name << " slope "
        << num(slope) << "</text>\n";
      ++row;
    }
  }
  // ---- MPF panel
  const nlohmann::json mpf = a.contains("mpf") ? a["mpf"]
                             : a.contains("fragments") && a["fragments"].contains("mpf")
                                 ? a["fragments"]["mpf"]
                                 : nlohmann::json::array();
  std::vector<std::pair<double, double>> m;
  for (const auto& e : mpf)
    if (e.is_array() && e.size() == 2 && e[0].is_number() && e[1].is_number() &&
        e[0].get<double>() > 0)
      m.emplace_back(std::log10(e[0].get<double>()), e[1].get<double>());
  if (!m.empty()) {
    Panel p{580, 30, 380, 340, std::floor(m.front().first - 0.1), std::ceil(m.back().first + 0.1),
            0, 1, false};
    axes(o, p, "x (mm)", "MPF", false);
    for (const auto& [x, y] : m)
      o << "<circle cx='" << num(p.px(x)) << "' cy='" << num(p.py(y))
        << "' r='3' fill='none' stroke='#1f4e9c'/>\n";
    const nlohmann::json sw = a.value("swebrec", nlohmann::json::object());
    int row = 0;
    for (const char* key : {"three_parameter", "five_parameter"}) {
      if (!sw.contains(key) || sw[key].value("status", "") != "ok") continue;
      const auto& f = sw[key];
      const double x50 = f["x50_mm"], xmax = f["x_max_mm"], b = f["b"];
      const double aa = f.contains("a") ? f["a"].get<double>() : 1.0;
      const double c = f.contains("c") ? f["c"].get<double>() : 1.0;
      std::vector<std::pair<double, double>> line;
      for (int k = 0; k <= 300; ++k) {
        const double lx = p.lx0 + (p.lx1 - p.lx0) * k / 300.0, x = std::pow(10.0, lx);
        double P = 1;
        if (x < xmax) {
          double g = std::pow(std::log(xmax / x) / std::log(xmax / x50), b);
          if (f.contains("a")) g = aa * g + (1 - aa) * std::pow((xmax / x - 1) / (xmax / x50 - 1), c);
          P = 1 / (1 + g);
        }
        line.emplace_back(lx, P);
      }
      const char* colour = row == 0 ? "black" : "#d08000";
      curve(o, p, line, std::string("stroke='") + colour + "' stroke-width='1.5'");
      o << "<text x='" << p.x0 + 8 << "' y='" << p.y0 + 16 + 15 * row << "' font-size='12' fill='"
        << colour << "'>Swebrec " << (row == 0 ? 3 : 5) << "-par, x50 " << num(x50) << " mm</text>\n";
      ++row;
    }
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace brisance::analysis
