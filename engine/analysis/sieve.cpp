#include "engine/analysis/sieve.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "engine/common/error.h"

namespace brisance::analysis {
namespace {

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n";
  auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

std::string row_field(int line, const char* field) {
  return "row " + std::to_string(line) + "/" + field;
}

// Strict number: the whole field must parse, and it must be finite.
double parse_number(const std::string& raw, int line, const char* field) {
  const std::string f = trim(raw);
  const std::string where = "row " + std::to_string(line) + ", " + field + ": ";
  if (f.empty()) throw InputError(row_field(line, field), where + "empty value");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(f.c_str(), &end);
  if (end != f.c_str() + f.size())
    throw InputError(row_field(line, field), where + "'" + f.substr(0, 40) + "' is not a number");
  if (!std::isfinite(v) || errno == ERANGE)
    throw InputError(row_field(line, field), where + "'" + f.substr(0, 40) + "' is not a finite number");
  return v;
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

}  // namespace

std::string SuspectRows::describe() const {
  return "row " + std::to_string(line) + " (" + fmt(mesh_mm) + " mm, " + fmt(mpf_percent) +
         " %) is below row " + std::to_string(prev_line) + " (" + fmt(prev_mesh_mm) + " mm, " +
         fmt(prev_mpf_percent) + " %): MPF cannot decrease with mesh size";
}

std::vector<SieveRow> drop_rows(const std::vector<SieveRow>& rows,
                                const std::vector<double>& meshes_mm,
                                std::vector<SieveRow>& dropped) {
  dropped.clear();
  auto same = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(a, b); };
  for (const double m : meshes_mm) {
    if (!(std::isfinite(m) && m > 0))
      throw InputError("drop_row", "--drop-row " + fmt(m) + ": must be a mesh size > 0 in mm");
    bool found = false;
    const SieveRow* nearest = nullptr;
    for (const auto& r : rows) {
      if (same(r.mesh_mm, m)) found = true;
      if (!nearest || std::abs(std::log(r.mesh_mm / m)) < std::abs(std::log(nearest->mesh_mm / m)))
        nearest = &r;
    }
    if (!found)
      throw InputError("drop_row", "--drop-row " + fmt(m) + ": no row has this mesh (nearest " +
                                       fmt(nearest->mesh_mm) + " mm, row " +
                                       std::to_string(nearest->line) + ")");
  }
  std::vector<SieveRow> kept;
  for (const auto& r : rows) {
    const bool drop = std::any_of(meshes_mm.begin(), meshes_mm.end(),
                                  [&](double m) { return same(r.mesh_mm, m); });
    (drop ? dropped : kept).push_back(r);
  }
  if (kept.size() < 2)
    throw InputError("drop_row", "--drop-row leaves " + std::to_string(kept.size()) +
                                     " row(s); need ≥ 2 meshes to form n(s)");
  return kept;
}

std::vector<SieveRow> parse_sieve_csv(const std::string& text) {
  std::vector<SieveRow> rows;
  std::istringstream in(text);
  std::string line_text;
  int line = 0;
  bool header_allowed = true;
  while (std::getline(in, line_text)) {
    ++line;
    const std::string t = trim(line_text);
    if (t.empty() || t[0] == '#') continue;
    const auto comma = t.find(',');
    if (header_allowed) {
      header_allowed = false;
      const char c = t[0];
      const bool numeric = (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+';
      if (!numeric) {
        if (comma == std::string::npos || trim(t.substr(0, comma)) != "mesh_mm" ||
            trim(t.substr(comma + 1)) != "mpf_percent")
          throw InputError("row " + std::to_string(line),
                           "row " + std::to_string(line) +
                               ": header must be 'mesh_mm,mpf_percent'");
        continue;
      }
    }
    if (comma == std::string::npos)
      throw InputError(row_field(line, "mpf_percent"),
                       "row " + std::to_string(line) + ": expected 2 fields 'mesh_mm,mpf_percent'");
    if (t.find(',', comma + 1) != std::string::npos)
      throw InputError("row " + std::to_string(line),
                       "row " + std::to_string(line) + ": more than 2 fields");
    SieveRow r;
    r.line = line;
    r.mesh_mm = parse_number(t.substr(0, comma), line, "mesh_mm");
    r.mpf_percent = parse_number(t.substr(comma + 1), line, "mpf_percent");
    const std::string at = "row " + std::to_string(line) + ", ";
    if (r.mesh_mm <= 0)
      throw InputError(row_field(line, "mesh_mm"),
                       at + "mesh_mm = " + fmt(r.mesh_mm) + ": must be > 0");
    if (r.mpf_percent < 0 || r.mpf_percent > 100)
      throw InputError(row_field(line, "mpf_percent"),
                       at + "mpf_percent = " + fmt(r.mpf_percent) + ": allowed range is 0–100");
    if (!rows.empty()) {
      const SieveRow& p = rows.back();
      if (r.mesh_mm <= p.mesh_mm)
        throw InputError(row_field(line, "mesh_mm"),
                         at + "mesh_mm = " + fmt(r.mesh_mm) + " is not above the previous mesh " +
                             fmt(p.mesh_mm) + " (row " + std::to_string(p.line) +
                             "): meshes must be strictly ascending");
    }
    rows.push_back(r);
  }
  if (rows.empty()) throw InputError("row 1", "sieve file has no data rows (need ≥ 2 'mesh_mm,mpf_percent' rows)");
  if (rows.size() < 2)
    throw InputError("row " + std::to_string(rows[0].line),
                     "row " + std::to_string(rows[0].line) +
                         ": only one data row; need ≥ 2 meshes to form n(s)");
  return rows;
}

NsData sieve_to_ns(const std::vector<SieveRow>& all_rows, std::optional<double> x_min_mm) {
  std::vector<SieveRow> rows;
  NsData out;
  out.source = "sieve";
  if (x_min_mm) {
    if (!(std::isfinite(*x_min_mm) && *x_min_mm > 0))
      throw InputError("x_min_mm", "--x-min = " + fmt(*x_min_mm) + ": must be a finite value > 0");
    for (const auto& r : all_rows)
      if (r.mesh_mm >= *x_min_mm * (1 - 1e-9)) rows.push_back(r);
    if (rows.size() < 2)
      throw InputError("x_min_mm", "--x-min = " + fmt(*x_min_mm) +
                                       " mm leaves fewer than 2 meshes (largest mesh " +
                                       fmt(all_rows.back().mesh_mm) + " mm)");
    if (std::abs(rows[0].mesh_mm - *x_min_mm) > 1e-9 * *x_min_mm)
      out.warnings.push_back("x_min " + fmt(*x_min_mm) + " mm is not a mesh; first bin is [0, " +
                             fmt(rows[0].mesh_mm) + "] mm");
  } else {
    rows = all_rows;
  }
  const double x_min = x_min_mm ? *x_min_mm : rows[0].mesh_mm;
  out.x_min_mm = x_min;
  const double xm3 = x_min * x_min * x_min;
  // Rows i-1, i with MPF decreasing: bins touching either row (edges at their meshes) are suspect.
  std::vector<int> suspect_at_row(rows.size(), -1);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (!(rows[i].mpf_percent < rows[i - 1].mpf_percent)) continue;
    SuspectRows sr;
    sr.line = rows[i].line;
    sr.mesh_mm = rows[i].mesh_mm;
    sr.mpf_percent = rows[i].mpf_percent;
    sr.prev_line = rows[i - 1].line;
    sr.prev_mesh_mm = rows[i - 1].mesh_mm;
    sr.prev_mpf_percent = rows[i - 1].mpf_percent;
    out.suspect_rows.push_back(sr);
    suspect_at_row[i] = suspect_at_row[i - 1] = static_cast<int>(out.suspect_rows.size() - 1);
  }
  std::size_t row_hi = 0;  // the row whose mesh is the bin's upper edge
  auto add = [&](double x_lo, double x_hi, double x, double d_mpf) {
    const int suspect = std::max(suspect_at_row[row_hi], row_hi > 0 ? suspect_at_row[row_hi - 1] : -1);
    if (!(d_mpf > 0)) return;
    const double deriv = d_mpf / (x_hi - x_lo);
    const double s = (x / x_min) * (x / x_min) * (x / x_min);
    NsPoint p;
    p.s = s;
    p.n = xm3 * deriv / (3 * x * x * s);
    p.x_lo_mm = x_lo;
    p.x_hi_mm = x_hi;
    p.s_lo = std::pow(x_lo / x_min, 3);
    p.s_hi = std::pow(x_hi / x_min, 3);
    p.suspect = suspect;
    out.points.push_back(p);
  };
  // The added point of Appendix A: bin [0, x_1] at x_min/2, with MPF(0) = 0.
  add(0.0, rows[0].mesh_mm, rows[0].mesh_mm / 2, rows[0].mpf_percent);
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    row_hi = i + 1;
    const double a = rows[i].mesh_mm, b = rows[i + 1].mesh_mm;
    add(a, b, std::sqrt(a * b), rows[i + 1].mpf_percent - rows[i].mpf_percent);
  }
  return out;
}

}  // namespace brisance::analysis
