#include "engine/scene/packing_import.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <string_view>

#include "engine/common/error.h"

namespace brisance {

namespace {

constexpr const char* kField = "/scene/packing_file";

/// Splits text into lines (without "\n" or "\r\n"), numbered from 1.
std::vector<std::string_view> split_lines(const std::string& text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    if (end == text.size()) break;
    start = end + 1;
  }
  if (!lines.empty() && lines.back().empty()) lines.pop_back();
  return lines;
}

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

/// The part of a line before a '#' comment, trimmed.
std::string_view strip_comment(std::string_view s) {
  const auto hash = s.find('#');
  return trim(hash == std::string_view::npos ? s : s.substr(0, hash));
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  if (sep == ' ') {
    std::size_t k = 0;
    while (k < s.size()) {
      while (k < s.size() && (s[k] == ' ' || s[k] == '\t')) ++k;
      std::size_t e = k;
      while (e < s.size() && s[e] != ' ' && s[e] != '\t') ++e;
      if (e > k) out.push_back(s.substr(k, e - k));
      k = e;
    }
    return out;
  }
  std::size_t k = 0;
  while (true) {
    const std::size_t e = s.find(sep, k);
    out.push_back(trim(s.substr(k, e == std::string_view::npos ? std::string_view::npos : e - k)));
    if (e == std::string_view::npos) break;
    k = e + 1;
  }
  return out;
}

bool parse_number(std::string_view token, double& v) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  return ec == std::errc() && end == token.data() + token.size() && std::isfinite(v);
}

/// Reports a problem on one line of the file.
class LineErrors {
 public:
  explicit LineErrors(const std::string& file) : file_(file) {}
  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw InputError(kField, file_ + " line " + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(kField, file_ + ": " + what); }
  double number(std::size_t line, std::string_view token, const std::string& column) const {
    double v = 0;
    if (!parse_number(token, v))
      fail(line, column + " = \"" + std::string(token) + "\" is not a finite number");
    return v;
  }

 private:
  std::string file_;
};

constexpr const char* kUnitNames = "m, cm, mm, um, nm, A";

/// The job's unit (scene.packing_length_unit) against what the file states; one must say it.
double resolve_unit(const std::string& job_unit, const std::string& file_unit, const std::string& where,
                    const LineErrors& errors, std::size_t line, std::string& chosen) {
  if (job_unit != "auto" && !file_unit.empty() && metres_per_unit(job_unit) != metres_per_unit(file_unit))
    errors.fail(line, where + " states lengths in " + file_unit + " but scene.packing_length_unit = \"" +
                          job_unit + "\"; set it to \"auto\" or to \"" + file_unit + "\"");
  chosen = file_unit.empty() ? job_unit : file_unit;
  if (chosen == "auto")
    errors.fail(line, where + " does not state its length unit; set scene.packing_length_unit (" +
                          std::string(kUnitNames) + ")");
  const double f = metres_per_unit(chosen);
  if (f == 0) errors.fail(line, "unknown length unit \"" + chosen + "\"; allowed " + kUnitNames);
  return f;
}

void add_sphere(ImportedSpheres& out, const LineErrors& errors, std::size_t line, double x, double y, double z,
                double r, double metres, Vec3 offset_m) {
  if (!(r > 0)) {
    std::ostringstream m;
    m << "radius " << r << " " << out.length_unit << ": every sphere needs a radius > 0";
    errors.fail(line, m.str());
  }
  out.spheres.push_back({Vec3{x * metres, y * metres, z * metres} + offset_m, r * metres});
  out.lines.push_back(line);
}

// ---- csv

struct CsvColumn {
  int index = -1;
  std::string unit;
};

ImportedSpheres parse_csv(const std::string& text, const std::string& job_unit, Vec3 offset_m,
                          ImportedSpheres out, const LineErrors& errors) {
  const auto lines = split_lines(text);
  std::size_t k = 0;
  while (k < lines.size() && (trim(lines[k]).empty() || trim(lines[k]).front() == '#')) ++k;
  if (k == lines.size()) errors.fail("no header and no spheres");
  const std::size_t header_line = k + 1;
  const auto names = split(trim(lines[k]), ',');
  CsvColumn x, y, z, size;
  bool diameter = false;
  for (std::size_t c = 0; c < names.size(); ++c) {
    std::string name(names[c]), unit;
    const auto us = name.rfind('_');
    if (us != std::string::npos && metres_per_unit(name.substr(us + 1)) > 0) {
      unit = name.substr(us + 1);
      name = name.substr(0, us);
    }
    CsvColumn* target = nullptr;
    if (name == "x") target = &x;
    else if (name == "y") target = &y;
    else if (name == "z") target = &z;
    else if (name == "r" || name == "radius") target = &size;
    else if (name == "d" || name == "diameter") {
      target = &size;
      diameter = true;
    }
    if (!target) continue;  // other columns (ids, types) are ignored
    if (target->index >= 0) errors.fail(header_line, "column \"" + std::string(names[c]) + "\" appears twice");
    *target = {static_cast<int>(c), unit};
  }
  if (x.index < 0 || y.index < 0 || z.index < 0 || size.index < 0) {
    double probe = 0;
    const bool numbers = !names.empty() && parse_number(names[0], probe);
    errors.fail(header_line, std::string(numbers ? "the first line holds numbers: " : "") +
                                 "a CSV packing starts with a header naming the columns x, y, z and r "
                                 "(radius) or d (diameter), each with its unit, e.g. x_mm,y_mm,z_mm,r_mm; got \"" +
                                 std::string(trim(lines[k])) + "\"");
  }
  std::string unit;
  for (const CsvColumn* c : {&x, &y, &z, &size}) {
    if (!unit.empty() && !c->unit.empty() && metres_per_unit(c->unit) != metres_per_unit(unit))
      errors.fail(header_line, "the columns state different units (" + unit + ", " + c->unit +
                                   "); give all of x, y, z and the size in one unit");
    if (unit.empty()) unit = c->unit;
  }
  for (const CsvColumn* c : {&x, &y, &z, &size})
    if (c->unit.empty() && !unit.empty())
      errors.fail(header_line, "column " + std::string(names[c->index]) +
                                   " has no unit while others have " + unit + "; name it " +
                                   std::string(names[c->index]) + "_" + unit);
  const double metres = resolve_unit(job_unit, unit, "the header", errors, header_line, out.length_unit);
  const std::size_t need = static_cast<std::size_t>(std::max({x.index, y.index, z.index, size.index})) + 1;
  for (++k; k < lines.size(); ++k) {
    const std::string_view row = trim(lines[k]);
    if (row.empty() || row.front() == '#') continue;
    const auto cells = split(row, ',');
    if (cells.size() < need)
      errors.fail(k + 1, "expected " + std::to_string(names.size()) + " comma-separated values (" +
                             std::string(trim(lines[header_line - 1])) + "), got " +
                             std::to_string(cells.size()));
    const double r = errors.number(k + 1, cells[size.index], std::string(names[size.index]));
    add_sphere(out, errors, k + 1, errors.number(k + 1, cells[x.index], std::string(names[x.index])),
               errors.number(k + 1, cells[y.index], std::string(names[y.index])),
               errors.number(k + 1, cells[z.index], std::string(names[z.index])), diameter ? 0.5 * r : r,
               metres, offset_m);
  }
  return out;
}

// ---- yade

ImportedSpheres parse_yade(const std::string& text, const std::string& job_unit, Vec3 offset_m,
                           ImportedSpheres out, const LineErrors& errors) {
  const auto lines = split_lines(text);
  double metres = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const std::string_view line = trim(lines[k]);
    if (line.empty()) continue;
    if (line.front() == '#') {
      // export.text/textExt name their columns: "#format x_y_z_r" (or x_y_z_r_matId, ...).
      const std::string_view body = trim(line.substr(1));
      if (body.rfind("format", 0) == 0 && trim(body.substr(6)).rfind("x_y_z_r", 0) != 0)
        errors.fail(k + 1, "the Yade file's columns are \"" + std::string(trim(body.substr(6))) +
                               "\"; brisance reads x_y_z_r (optionally followed by more columns)");
      continue;
    }
    if (metres == 0) metres = resolve_unit(job_unit == "auto" ? "m" : job_unit, "", "", errors, k + 1, out.length_unit);
    const auto cells = split(line, ' ');
    if (cells.size() < 4)
      errors.fail(k + 1, "expected 4 numbers x y z r separated by blanks, got \"" + std::string(line) + "\"");
    add_sphere(out, errors, k + 1, errors.number(k + 1, cells[0], "x"), errors.number(k + 1, cells[1], "y"),
               errors.number(k + 1, cells[2], "z"), errors.number(k + 1, cells[3], "r"), metres, offset_m);
  }
  return out;
}

// ---- lammps

/// The unit of length of a LAMMPS `units` style, "" for lj (reduced units have none).
std::string lammps_length_unit(const std::string& style) {
  static const std::map<std::string, std::string> units = {
      {"si", "m"}, {"cgs", "cm"}, {"micro", "um"}, {"nano", "nm"}, {"real", "A"}, {"metal", "A"}};
  const auto it = units.find(style);
  return it == units.end() ? "" : it->second;
}

bool is_section_keyword(std::string_view line) {
  static constexpr std::string_view names[] = {
      "Atoms", "Velocities", "Masses", "Ellipsoids", "Lines", "Triangles", "Bodies", "Bonds",
      "Angles", "Dihedrals", "Impropers", "Pair Coeffs", "PairIJ Coeffs", "Bond Coeffs",
      "Angle Coeffs", "Dihedral Coeffs", "Improper Coeffs", "BondBond Coeffs", "BondAngle Coeffs",
      "MiddleBondTorsion Coeffs", "EndBondTorsion Coeffs", "AngleTorsion Coeffs",
      "AngleAngleTorsion Coeffs", "BondBond13 Coeffs", "AngleAngle Coeffs"};
  const std::string_view head = strip_comment(line);
  return std::find(std::begin(names), std::end(names), head) != std::end(names);
}

ImportedSpheres parse_lammps(const std::string& text, const std::string& job_unit, Vec3 offset_m,
                             ImportedSpheres out, const LineErrors& errors) {
  const auto lines = split_lines(text);
  if (lines.empty()) errors.fail("empty file");
  // Line 1 is the title; write_data ends it with "units = <style>".
  std::string file_unit;
  const std::string title(lines[0]);
  if (const auto u = title.find("units = "); u != std::string::npos) {
    std::istringstream in(title.substr(u + 8));
    std::string style;
    in >> style;
    file_unit = lammps_length_unit(style);
    if (file_unit.empty() && job_unit == "auto")
      errors.fail(1, "LAMMPS units style \"" + style + "\" has no length unit; set scene.packing_length_unit (" +
                         std::string(kUnitNames) + ")");
  }
  std::uint64_t atoms = 0;
  bool have_atoms = false;
  double box[3][2] = {{0, 0}, {0, 0}, {0, 0}};
  std::size_t k = 1;
  for (; k < lines.size(); ++k) {
    if (is_section_keyword(lines[k])) break;
    const std::string_view line = strip_comment(lines[k]);
    if (line.empty()) continue;
    const auto words = split(line, ' ');
    if (words.size() == 2 && words[1] == "atoms") {
      double n = 0;
      if (!parse_number(words[0], n) || n < 0 || n != std::floor(n))
        errors.fail(k + 1, "\"" + std::string(words[0]) + " atoms\": the atom count must be a whole number");
      atoms = static_cast<std::uint64_t>(n);
      have_atoms = true;
    } else if (words.size() == 4 && words[2].size() == 3 && words[2][0] >= 'x' && words[2][0] <= 'z' &&
               words[2].substr(1) == "lo" && words[3].size() == 3 && words[3][0] == words[2][0] &&
               words[3].substr(1) == "hi") {  // "xlo xhi": the periodic box, to unwrap image flags
      const int axis = words[3][0] - 'x';
      box[axis][0] = errors.number(k + 1, words[0], std::string(words[2]));
      box[axis][1] = errors.number(k + 1, words[1], std::string(words[3]));
    }
  }
  if (!have_atoms) errors.fail("no \"N atoms\" line in the header; is this a LAMMPS data file?");
  const double metres = resolve_unit(job_unit, file_unit, "the title (units = ...)", errors, 1, out.length_unit);

  // Find "Atoms" and read exactly `atoms` rows after it (blank lines before the first row).
  std::size_t atoms_line = 0;
  for (; k < lines.size(); ++k)
    if (strip_comment(lines[k]) == "Atoms") {
      atoms_line = k + 1;
      break;
    }
  if (atoms_line == 0) errors.fail("no Atoms section");
  const std::string_view keyword = trim(lines[k]);
  if (const auto hash = keyword.find('#'); hash != std::string_view::npos) {
    const std::string style(trim(keyword.substr(hash + 1)));
    if (style != "sphere")
      errors.fail(atoms_line, "the Atoms section is atom_style " + style +
                                  "; brisance reads atom_style sphere (id type diameter density x y z)");
  }
  struct Row {
    std::uint64_t id;
    std::size_t line;
    double x, y, z, r;
  };
  std::vector<Row> rows;
  rows.reserve(atoms);
  for (++k; k < lines.size() && rows.size() < atoms; ++k) {
    const std::string_view line = strip_comment(lines[k]);
    if (line.empty() && rows.empty()) continue;
    if (line.empty() || is_section_keyword(lines[k]))
      errors.fail(k + 1, "the Atoms section ends after " + std::to_string(rows.size()) + " rows; the header says " +
                             std::to_string(atoms) + " atoms");
    const auto w = split(line, ' ');
    if (w.size() != 7 && w.size() != 10)
      errors.fail(k + 1, "an atom_style sphere row has 7 values (id type diameter density x y z) or 10 "
                         "(with image flags ix iy iz); got " + std::to_string(w.size()));
    Row row{0, k + 1, 0, 0, 0, 0};
    const double id = errors.number(k + 1, w[0], "atom-ID");
    if (id < 1 || id != std::floor(id)) errors.fail(k + 1, "atom-ID " + std::string(w[0]) + " must be a whole number >= 1");
    row.id = static_cast<std::uint64_t>(id);
    const double diameter = errors.number(k + 1, w[2], "diameter");
    double p[3];
    for (int a = 0; a < 3; ++a) {
      p[a] = errors.number(k + 1, w[4 + a], std::string(1, char('x' + a)));
      if (w.size() == 10) {
        const double image = errors.number(k + 1, w[7 + a], std::string("image flag i") + char('x' + a));
        p[a] += image * (box[a][1] - box[a][0]);  // unwrap a periodic image
      }
    }
    row.x = p[0];
    row.y = p[1];
    row.z = p[2];
    row.r = 0.5 * diameter;
    if (!(diameter > 0)) errors.fail(k + 1, "diameter " + std::string(w[2]) + ": every sphere needs a diameter > 0");
    rows.push_back(row);
  }
  if (rows.size() < atoms)
    errors.fail("the Atoms section holds " + std::to_string(rows.size()) + " rows; the header says " +
                std::to_string(atoms) + " atoms");
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i].id == rows[i - 1].id)
      errors.fail(std::max(rows[i].line, rows[i - 1].line),
                  "atom-ID " + std::to_string(rows[i].id) + " appears twice (also on line " +
                      std::to_string(std::min(rows[i].line, rows[i - 1].line)) + ")");
  for (const Row& row : rows) add_sphere(out, errors, row.line, row.x, row.y, row.z, row.r, metres, offset_m);
  return out;
}

}  // namespace

double metres_per_unit(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 1e-2;
  if (unit == "mm") return 1e-3;
  if (unit == "um") return 1e-6;
  if (unit == "nm") return 1e-9;
  if (unit == "A") return 1e-10;
  return 0.0;
}

std::string detect_packing_format(const std::string& head) {
  const std::string start = head.substr(0, std::min<std::size_t>(head.size(), 1 << 16));  // the views point into it
  const auto lines = split_lines(start);
  for (std::size_t k = 1; k < lines.size() && k < 60; ++k) {
    const auto words = split(strip_comment(lines[k]), ' ');
    double n = 0;
    if (words.size() == 2 && words[1] == "atoms" && parse_number(words[0], n)) return "lammps";
  }
  for (const auto& line : lines) {
    const std::string_view row = trim(line);
    if (row.empty() || row.front() == '#') continue;
    const bool text = std::any_of(row.begin(), row.end(), [](char c) {
      return c == ',' || (std::isalpha(static_cast<unsigned char>(c)) && c != 'e' && c != 'E');
    });
    return text ? "csv" : "yade";
  }
  return "yade";
}

ImportedSpheres parse_sphere_text(const std::string& text, const std::string& format,
                                  const std::string& length_unit, Vec3 offset_m, const std::string& file) {
  ImportedSpheres out;
  out.file = file;
  out.format = format;
  const LineErrors errors(out.file);
  if (format == "csv") return parse_csv(text, length_unit, offset_m, std::move(out), errors);
  if (format == "yade") return parse_yade(text, length_unit, offset_m, std::move(out), errors);
  if (format == "lammps") return parse_lammps(text, length_unit, offset_m, std::move(out), errors);
  throw InputError("/scene/packing_format", "scene.packing_format = \"" + format +
                                                "\" is not a text format; allowed csv, lammps, yade");
}

}  // namespace brisance
