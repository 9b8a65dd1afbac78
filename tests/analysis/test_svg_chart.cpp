// The SVG charts: text is escaped, log axes get decade ticks, a panel without data says so.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/analysis/fragment_plots.h"
#include "engine/analysis/svg_chart.h"

namespace brisance::analysis {
namespace {

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(SvgChart, TitlesAxesAndLegendAreEscapedText) {
  ChartPanel p;
  p.title = "a <title> & \"quotes\" 'too'";
  p.definition = "x < y";
  p.x = {"time t (µs)", false};
  p.y = {"n(s) (fragments per unit s)", true};
  p.series.push_back({"data <1>", {1, 10, 100}, {1, 0.1, 0.001}, ChartSeries::Style::points, "#123456"});
  p.series.push_back({"", {1, 100}, {2, 0.002}, ChartSeries::Style::dashed, "red"});
  const std::string svg = render_svg({p});
  EXPECT_TRUE(has(svg, "a &lt;title&gt; &amp; &quot;quotes&quot; &apos;too&apos;"));
  EXPECT_TRUE(has(svg, "x &lt; y"));
  EXPECT_TRUE(has(svg, "time t (µs)"));
  EXPECT_TRUE(has(svg, "data &lt;1&gt;"));
  EXPECT_FALSE(has(svg, "<title>"));
  // log y from 1e-3 to 1: decade ticks 10^-3 ... 10^0
  for (const char* tick : {">-3</tspan>", ">0</tspan>"}) EXPECT_TRUE(has(svg, tick)) << tick;
  EXPECT_EQ(std::count(svg.begin(), svg.end(), '\n') > 10, true);
  EXPECT_TRUE(has(svg, "stroke-dasharray"));
}

TEST(SvgChart, PanelWithoutDataSaysSo) {
  ChartPanel p;
  p.title = "empty";
  p.y = {"y", true};
  p.series.push_back({"zeros on a log axis", {1, 2}, {0, -1}, ChartSeries::Style::points, "black"});
  EXPECT_TRUE(has(render_svg({p}), "no data to plot"));
}

TEST(FragmentPlots, LawTermsAreLabelledWithTheirParameters) {
  nlohmann::json a = {{"fragments", {{"n_s", {{1, 100}, {2, 30}, {4, 9}, {8, 3}}}, {"mpf", {{0.1, 0.2}, {1, 1}}}}},
                      {"fit",
                       {{"status", "ok"}, {"selected", "eq3_1"}, {"variant", "eq3_1:crushing+intermediate"},
                        {"lnC1", std::log(100.0)}, {"beta", 2.2}, {"beta_err", 0.1}, {"lnC2", std::log(20.0)},
                        {"alpha", 1.6}, {"alpha_err", 0.05}, {"s_i", 50.0}, {"s_i_err", 5.0}, {"s_b", nullptr},
                        {"s_f", nullptr}, {"r2", 0.99}, {"aicc", -3.0}}}};
  const std::string svg = render_svg({ns_panel(a), mpf_panel(a)});
  EXPECT_TRUE(has(svg, "crushing: C₁ s^−β (β = 2.2 ± 0.1)")) << svg;
  EXPECT_TRUE(has(svg, "intermediate: C₂ s^−α e^(−s/s_i) (s_i = 50 ± 5)"));
  EXPECT_FALSE(has(svg, "boulders:"));
  EXPECT_TRUE(has(svg, "α = 1.6 ± 0.05"));
  EXPECT_TRUE(has(svg, "fit eq3_1:crushing+intermediate"));
}

}  // namespace
}  // namespace brisance::analysis
