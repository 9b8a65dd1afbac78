#pragma once
// Charts as SVG text, written directly (no plotting dependency): one or more panels side by
// side, each with a title, a definition line under it, labelled axes (linear or log10) and a
// legend. Used for the fragment size plots (`brisance fit --plot`, `brisance plot`) and the
// time series of a run.
#include <string>
#include <vector>

namespace brisance::analysis {

struct ChartSeries {
  enum class Style { points, line, dashed };
  std::string label;         ///< legend text; empty: not in the legend
  std::vector<double> x, y;  ///< data units; non-finite values (and ≤ 0 on a log axis) are skipped
  Style style = Style::line;
  std::string colour = "black";
};

struct ChartAxis {
  std::string label;  ///< what is plotted, with its unit, e.g. "time t (µs)"
  bool log = false;
};

struct ChartPanel {
  std::string title;
  std::string definition;  ///< one line under the title: what the quantities mean
  ChartAxis x, y;
  std::vector<ChartSeries> series;
  std::vector<std::string> notes;  ///< extra lines under the legend (fit summary, warnings)
};

/// The panels laid out left to right, `panel_width` × `panel_height` pixels each (axes and
/// labels included). A panel without any plottable point says so instead of drawing axes.
std::string render_svg(const std::vector<ChartPanel>& panels, double panel_width = 520,
                       double panel_height = 420);

/// Text made safe for SVG/XML character data and attribute values.
std::string xml_escape(const std::string& text);

}  // namespace brisance::analysis
