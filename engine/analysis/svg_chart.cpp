#include "engine/analysis/svg_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace brisance::analysis {

namespace {

constexpr double kLeft = 78, kRight = 18, kTop = 58, kBottom = 52;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.5g", v);
  return buf;
}

/// Position along an axis in "axis units" (log10 of the value on a log axis); NaN when the value
/// cannot be shown.
double to_axis(double v, bool log) {
  if (!std::isfinite(v)) return NAN;
  if (!log) return v;
  return v > 0 ? std::log10(v) : NAN;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double a) {
    if (std::isfinite(a)) {
      lo = std::min(lo, a);
      hi = std::max(hi, a);
    }
  }
  bool empty() const { return !(lo <= hi); }
};

/// Widens a data range to something worth drawing: whole decades on a log axis, 5 % margins on a
/// linear one, and a non-zero span either way.
Range padded(Range r, bool log) {
  if (log) {
    double lo = std::floor(r.lo), hi = std::ceil(r.hi);
    if (hi - lo < 1) {
      lo -= 0.5;
      hi += 0.5;
    }
    return {lo, hi};
  }
  double span = r.hi - r.lo;
  if (span <= 0) span = std::max(std::abs(r.hi), 1.0) * 0.1;
  return {r.lo - 0.05 * span, r.hi + 0.05 * span};
}

/// Tick positions (axis units) and their labels.
struct Ticks {
  std::vector<double> at;
  std::vector<std::string> label;
};

Ticks ticks(const Range& r, bool log) {
  Ticks t;
  if (log) {
    const int first = static_cast<int>(std::ceil(r.lo - 1e-9)), last = static_cast<int>(std::floor(r.hi + 1e-9));
    const int every = std::max(1, (last - first) / 7 + 1);
    for (int d = first; d <= last; d += every) {
      t.at.push_back(d);
      t.label.push_back("10<tspan dy='-6' font-size='9'>" + std::to_string(d) + "</tspan>");
    }
    return t;
  }
  const double raw = (r.hi - r.lo) / 5;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  for (double v = std::ceil(r.lo / step) * step; v <= r.hi + 1e-9 * step; v += step) {
    const double clean = std::abs(v) < 1e-12 * step ? 0.0 : v;
    t.at.push_back(clean);
    t.label.push_back(num(clean));
  }
  return t;
}

void panel_svg(std::ostringstream& o, const ChartPanel& p, double x0, double w, double h, int index) {
  o << "<g>\n<text x='" << x0 + w / 2 << "' y='20' font-size='15' font-weight='bold' text-anchor='middle'>"
    << xml_escape(p.title) << "</text>\n";
  if (!p.definition.empty())
    o << "<text x='" << x0 + w / 2 << "' y='38' font-size='11' fill='#444' text-anchor='middle'>"
      << xml_escape(p.definition) << "</text>\n";
  const double bx = x0 + kLeft, by = kTop, bw = w - kLeft - kRight, bh = h - kTop - kBottom;

  Range xr, yr, yr_points;
  bool any_points = false;
  for (const auto& s : p.series)
    for (std::size_t k = 0; k < std::min(s.x.size(), s.y.size()); ++k) {
      const double ax = to_axis(s.x[k], p.x.log), ay = to_axis(s.y[k], p.y.log);
      if (!std::isfinite(ax) || !std::isfinite(ay)) continue;
      xr.add(ax);
      yr.add(ay);
      if (s.style == ChartSeries::Style::points) {
        yr_points.add(ay);
        any_points = true;
      }
    }
  if (xr.empty()) {
    o << "<rect x='" << bx << "' y='" << by << "' width='" << bw << "' height='" << bh
      << "' fill='none' stroke='#999'/>\n<text x='" << bx + bw / 2 << "' y='" << by + bh / 2
      << "' font-size='13' text-anchor='middle' fill='#666'>no data to plot</text>\n</g>\n";
    return;
  }
  // Fitted curves may run far below the data on a log axis: the data set the y range.
  const Range X = padded(xr, p.x.log), Y = padded(any_points ? yr_points : yr, p.y.log);
  const auto px = [&](double a) { return bx + (a - X.lo) / (X.hi - X.lo) * bw; };
  const auto py = [&](double a) { return by + bh - (a - Y.lo) / (Y.hi - Y.lo) * bh; };

  const Ticks xt = ticks(X, p.x.log), yt = ticks(Y, p.y.log);
  for (std::size_t k = 0; k < xt.at.size(); ++k) {
    const double X0 = px(xt.at[k]);
    o << "<line x1='" << num(X0) << "' y1='" << by << "' x2='" << num(X0) << "' y2='" << by + bh
      << "' stroke='#e4e4e4'/><text x='" << num(X0) << "' y='" << by + bh + 17
      << "' font-size='11' text-anchor='middle'>" << xt.label[k] << "</text>\n";
  }
  for (std::size_t k = 0; k < yt.at.size(); ++k) {
    const double Y0 = py(yt.at[k]);
    o << "<line x1='" << bx << "' y1='" << num(Y0) << "' x2='" << bx + bw << "' y2='" << num(Y0)
      << "' stroke='#e4e4e4'/><text x='" << bx - 6 << "' y='" << num(Y0 + 4)
      << "' font-size='11' text-anchor='end'>" << yt.label[k] << "</text>\n";
  }
  o << "<rect x='" << bx << "' y='" << by << "' width='" << bw << "' height='" << bh
    << "' fill='none' stroke='black'/>\n";
  o << "<text x='" << bx + bw / 2 << "' y='" << h - 12 << "' font-size='13' text-anchor='middle'>"
    << xml_escape(p.x.label) << "</text>\n";
  const double ylx = x0 + 18, yly = by + bh / 2;
  o << "<text x='" << ylx << "' y='" << yly << "' font-size='13' text-anchor='middle' transform='rotate(-90 "
    << ylx << " " << yly << ")'>" << xml_escape(p.y.label) << "</text>\n";

  o << "<clipPath id='plot" << index << "'><rect x='" << bx << "' y='" << by << "' width='" << bw
    << "' height='" << bh << "'/></clipPath>\n<g clip-path='url(#plot" << index << ")'>\n";
  for (const auto& s : p.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    if (s.style == ChartSeries::Style::points) {
      for (std::size_t k = 0; k < n; ++k) {
        const double ax = to_axis(s.x[k], p.x.log), ay = to_axis(s.y[k], p.y.log);
        if (!std::isfinite(ax) || !std::isfinite(ay)) continue;
        o << "<circle cx='" << num(px(ax)) << "' cy='" << num(py(ay)) << "' r='3' fill='none' stroke='"
          << xml_escape(s.colour) << "'/>\n";
      }
      continue;
    }
    const std::string dash = s.style == ChartSeries::Style::dashed ? " stroke-dasharray='6,4'" : "";
    std::string points;
    const auto flush = [&] {
      if (!points.empty())
        o << "<polyline fill='none' stroke='" << xml_escape(s.colour) << "' stroke-width='1.6'" << dash
          << " points='" << points << "'/>\n";
      points.clear();
    };
    for (std::size_t k = 0; k < n; ++k) {
      const double ax = to_axis(s.x[k], p.x.log), ay = to_axis(s.y[k], p.y.log);
      if (!std::isfinite(ax) || !std::isfinite(ay)) {
        flush();
        continue;
      }
      points += num(px(ax)) + "," + num(py(ay)) + " ";
    }
    flush();
  }
  o << "</g>\n";

  // Legend and notes, top right inside the box.
  std::vector<const ChartSeries*> shown;
  for (const auto& s : p.series)
    if (!s.label.empty()) shown.push_back(&s);
  const std::size_t rows = shown.size() + p.notes.size();
  if (rows > 0) {
    std::size_t longest = 0;
    for (const auto* s : shown) longest = std::max(longest, s->label.size() + 5);
    for (const auto& n : p.notes) longest = std::max(longest, n.size());
    const double lw = std::min(bw - 10, 6.2 * static_cast<double>(longest) + 16), lh = 15.0 * rows + 8;
    const double lx = bx + bw - lw - 6, ly = by + 6;
    o << "<rect x='" << num(lx) << "' y='" << ly << "' width='" << num(lw) << "' height='" << lh
      << "' fill='white' fill-opacity='0.85' stroke='#bbb'/>\n";
    double row_y = ly + 15;
    for (const auto* s : shown) {
      const double sx = lx + 8;
      if (s->style == ChartSeries::Style::points)
        o << "<circle cx='" << sx + 10 << "' cy='" << row_y - 4 << "' r='3' fill='none' stroke='"
          << xml_escape(s->colour) << "'/>";
      else
        o << "<line x1='" << sx << "' y1='" << row_y - 4 << "' x2='" << sx + 20 << "' y2='" << row_y - 4
          << "' stroke='" << xml_escape(s->colour) << "' stroke-width='1.6'"
          << (s->style == ChartSeries::Style::dashed ? " stroke-dasharray='6,4'" : "") << "/>";
      o << "<text x='" << sx + 26 << "' y='" << row_y << "' font-size='11'>" << xml_escape(s->label) << "</text>\n";
      row_y += 15;
    }
    for (const auto& n : p.notes) {
      o << "<text x='" << lx + 8 << "' y='" << row_y << "' font-size='11' fill='#333'>" << xml_escape(n)
        << "</text>\n";
      row_y += 15;
    }
  }
  o << "</g>\n";
}

}  // namespace

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '\'': out += "&apos;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string render_svg(const std::vector<ChartPanel>& panels, double panel_width, double panel_height) {
  std::ostringstream o;
  const double W = panel_width * static_cast<double>(std::max<std::size_t>(1, panels.size()));
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W
    << "\" height=\"" << panel_height << "\" viewBox=\"0 0 " << W << " " << panel_height
    << "\" font-family=\"DejaVu Sans, sans-serif\">\n<rect width='100%' height='100%' fill='white'/>\n";
  for (std::size_t k = 0; k < panels.size(); ++k)
    panel_svg(o, panels[k], panel_width * static_cast<double>(k), panel_width, panel_height, static_cast<int>(k));
  o << "</svg>\n";
  return o.str();
}

}  // namespace brisance::analysis
