#include "engine/apps/run_plots.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <optional>

#include <nlohmann/json.hpp>

#include "engine/analysis/fragment_plots.h"
#include "engine/analysis/plot_file.h"
#include "engine/analysis/svg_chart.h"
#include "engine/api/run_files.h"
#include "engine/common/error.h"
#include "engine/io/json_file.h"
#include "engine/io/table_csv.h"

namespace brisance {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using analysis::ChartPanel;
using analysis::ChartSeries;

const char* const kColours[] = {"#1f4e9c", "#d08000", "#008040", "#a00060", "#e03030",
                                "#3090e0", "#707070", "#8050c0", "black", "#60a000"};

/// The history as columns: history.csv while it exists (it grows during the run), else the
/// result's "history" object.
NumericTable history_of(const fs::path& dir, const json* result) {
  std::error_code ec;
  const fs::path csv = dir / run_files::kHistory;
  if (fs::is_regular_file(csv, ec)) {
    std::ifstream in(csv, std::ios::binary);
    return read_numeric_csv(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()),
                            csv.string());
  }
  NumericTable t;
  if (!result || !result->contains("history") || !(*result)["history"].is_object()) return t;
  for (const auto& [name, values] : (*result)["history"].items()) {
    if (!values.is_array()) continue;
    t.names.push_back(name);
    auto& column = t.columns[name];
    for (const auto& v : values) column.push_back(v.is_number() ? v.get<double>() : NAN);
  }
  return t;
}

/// One series per replica of column `name` against t_us.
std::vector<ChartSeries> per_replica(const NumericTable& t, const std::string& name, const std::string& label,
                                     std::size_t colour, ChartSeries::Style style = ChartSeries::Style::line) {
  std::vector<ChartSeries> out;
  if (!t.columns.count(name) || !t.columns.count("t_us")) return out;
  const auto& time = t.columns.at("t_us");
  const auto& value = t.columns.at(name);
  const std::vector<double> none(time.size(), 0.0);
  const auto& replica = t.columns.count("replica") ? t.columns.at("replica") : none;
  double replicas = 0;
  for (double r : replica) replicas = std::max(replicas, r + 1);
  for (int r = 0; r < static_cast<int>(replicas); ++r) {
    ChartSeries s{label + (replicas > 1 ? " (replica " + std::to_string(r + 1) + ")" : ""), {}, {}, style,
                  kColours[(colour + static_cast<std::size_t>(r)) % std::size(kColours)]};
    for (std::size_t k = 0; k < time.size(); ++k)
      if (replica[k] == r) {
        s.x.push_back(time[k]);
        s.y.push_back(value[k]);
      }
    out.push_back(std::move(s));
  }
  return out;
}

void append(std::vector<ChartSeries>& to, std::vector<ChartSeries> more) {
  for (auto& s : more) to.push_back(std::move(s));
}

ChartPanel energy_panel(const NumericTable& t) {
  ChartPanel p;
  p.title = "Energy accounts";
  p.definition = "total = kinetic + elastic + contact + dissipated + broken − external work − contact onset";
  p.x = {"simulated time t (µs)", false};
  p.y = {"energy (J)", false};
  std::size_t colour = 0;
  for (const auto& name : t.names) {
    if (name.size() < 3 || name.compare(name.size() - 2, 2, "_J") != 0) continue;
    // Only the first replica: the accounts of several replicas on one axis are unreadable.
    auto series = per_replica(t, name, name, colour++);
    if (!series.empty()) {
      if (name == "total_J") series.front().style = ChartSeries::Style::dashed;
      series.front().label = name;
      p.series.push_back(std::move(series.front()));
    }
  }
  return p;
}

ChartPanel balance_panel(const NumericTable& t) {
  ChartPanel p;
  p.title = "Energy balance error";
  p.definition = "|total − total at t = 0| / energy scale: stays small in a trustworthy run";
  p.x = {"simulated time t (µs)", false};
  p.y = {"balance error (dimensionless)", false};
  append(p.series, per_replica(t, "balance_error", "balance error", 0));
  return p;
}

ChartPanel beams_panel(const NumericTable& t) {
  ChartPanel p;
  p.title = "Broken beams";
  p.definition = "beams broken so far (a broken beam never heals)";
  p.x = {"simulated time t (µs)", false};
  p.y = {"broken beams (count)", false};
  append(p.series, per_replica(t, "broken_beams", "broken beams", 0));
  return p;
}

ChartPanel fragments_panel(const NumericTable& t) {
  ChartPanel p;
  p.title = "Fragments";
  p.definition = "fragments: sets of particles joined by intact beams (single particles count)";
  p.x = {"simulated time t (µs)", false};
  p.y = {"count (fragments; particles in the largest)", true};
  append(p.series, per_replica(t, "fragments", "fragments", 0));
  append(p.series, per_replica(t, "largest_fragment", "particles in the largest fragment", 3,
                               ChartSeries::Style::dashed));
  return p;
}

void write(const PlotRequest& r, const fs::path& dir, const std::string& stem, const std::string& svg,
           std::vector<fs::path>& written) {
  for (const char* ext : {".svg", ".png"}) {
    if ((ext[1] == 's' && !r.svg) || (ext[1] == 'p' && !r.png)) continue;
    const fs::path path = dir / (stem + ext);
    analysis::write_plot(path, svg, "--format");
    written.push_back(path);
  }
}

}  // namespace

std::vector<fs::path> write_run_plots(const PlotRequest& r) {
  std::error_code ec;
  const fs::path result_path = r.run_dir / run_files::kResult;
  std::optional<json> result;
  if (fs::is_regular_file(result_path, ec)) result = read_json_file(result_path);
  const NumericTable history = history_of(r.run_dir, result ? &*result : nullptr);
  if (!result && history.rows() == 0)
    throw InputError("DIR", r.run_dir.string() + " holds neither " + run_files::kResult + " nor " +
                                run_files::kHistory + ": is it a run's folder (brisance run --out DIR)?");
  const fs::path out = r.out_dir.empty() ? r.run_dir / "plots" : r.out_dir;
  fs::create_directories(out, ec);
  if (ec) throw InputError("--out", "cannot create " + out.string() + ": " + ec.message());

  std::vector<fs::path> written;
  if (result && result->contains("fragments"))
    write(r, out, "fragment_size_distribution",
          analysis::render_svg({analysis::ns_panel(*result), analysis::mpf_panel(*result)}), written);
  if (history.rows() > 0) {
    write(r, out, "energy", analysis::render_svg({energy_panel(history), balance_panel(history)}), written);
    write(r, out, "fracture", analysis::render_svg({beams_panel(history), fragments_panel(history)}), written);
  }
  return written;
}

}  // namespace brisance
