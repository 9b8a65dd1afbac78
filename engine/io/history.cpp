#include "engine/io/history.h"

#include <charconv>
#include <cmath>
#include <limits>

#include "engine/analysis/fit_api.h"
#include "engine/common/error.h"
#include "engine/io/json_file.h"

namespace brisance {

namespace {
/// The energy accounts' names, in EnergyAccount::to_json's order.
std::vector<std::string> energy_columns() {
  std::vector<std::string> names;
  const nlohmann::json accounts = EnergyAccount{}.to_json();
  for (const auto& [k, v] : accounts.items()) names.push_back(k);
  return names;
}
}  // namespace

const std::vector<std::string>& History::columns() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> c = {"replica", "step", "t_us"};
    for (auto& e : energy_columns()) c.push_back(e);
    for (const char* s : {"broken_beams", "intact_beams", "fragments", "largest_fragment",
                          "contact_candidates", "wall_s"})
      c.push_back(s);
    return c;
  }();
  return c;
}

std::vector<double> History::row(Simulation& sim, int replica, double wall_s, bool whole_model) {
  const Model& m = sim.model();
  std::vector<double> r = {double(replica), double(sim.steps()), sim.time_s() * 1e6};
  const nlohmann::json e = sim.energy().to_json();
  for (const auto& [k, v] : e.items()) r.push_back(v.get<double>());
  r.push_back(double(sim.broken_beams()));
  if (whole_model) {
    const analysis::FragmentLabels labels = analysis::label_fragments(
        m.particles.size(), m.beams.i.data(), m.beams.j.data(), m.beams.intact.data(), m.beams.size());
    std::uint64_t largest = 0;
    for (std::uint64_t s : labels.size) largest = std::max(largest, s);
    r.push_back(double(m.beams.count_intact()));
    r.push_back(double(labels.size.size()));
    r.push_back(double(largest));
    r.push_back(double(sim.contacts().candidates()));
  } else {
    r.insert(r.end(), 4, std::numeric_limits<double>::quiet_NaN());
  }
  r.push_back(wall_s);
  return r;
}

nlohmann::json History::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  const auto& c = columns();
  for (std::size_t k = 0; k < c.size(); ++k) {
    nlohmann::json col = nlohmann::json::array();
    const bool integer = c[k] == "replica" || c[k] == "step" || c[k] == "broken_beams" ||
                         c[k] == "intact_beams" || c[k] == "fragments" ||
                         c[k] == "largest_fragment" || c[k] == "contact_candidates";
    for (const auto& r : rows_) {
      if (integer && std::isfinite(r[k]))
        col.push_back(static_cast<std::uint64_t>(r[k]));
      else if (std::isfinite(r[k]))
        col.push_back(r[k]);
      else
        col.push_back(nullptr);
    }
    j[c[k]] = std::move(col);
  }
  return j;
}

nlohmann::json History::rows_json() const { return rows_; }

History History::from_rows_json(const nlohmann::json& rows) {
  History h;
  for (const auto& r : rows) {
    if (!r.is_array() || r.size() != columns().size())
      throw InputError("checkpoint", "the history in the checkpoint has another column count");
    h.rows_.push_back(r.get<std::vector<double>>());
  }
  return h;
}

std::string History::csv_header() {
  std::string s;
  for (const auto& c : columns()) s += (s.empty() ? "" : ",") + c;
  return s + "\n";
}

std::string History::csv_line(const std::vector<double>& row) {
  std::string s;
  char buf[40];
  for (std::size_t k = 0; k < row.size(); ++k) {
    if (k) s += ',';
    const auto r = std::to_chars(buf, buf + sizeof buf, row[k]);
    s.append(buf, r.ptr);
  }
  return s + "\n";
}

HistoryFile::HistoryFile(const std::filesystem::path& path, const History& so_far) : path_(path) {
  std::string text = History::csv_header();
  for (const auto& r : so_far.rows()) text += History::csv_line(r);
  write_file_atomic(path_, text);
  out_.open(path_, std::ios::app | std::ios::binary);
  if (!out_) throw InputError(path_.string(), "cannot open for appending");
}

void HistoryFile::append(const std::vector<double>& row) {
  out_ << History::csv_line(row);
  out_.flush();
}

}  // namespace brisance
