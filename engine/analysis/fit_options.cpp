#include "engine/analysis/fit_options.h"

#include <cmath>
#include <cstdlib>

#include "engine/common/error.h"

namespace brisance::analysis {

const char* const kFitOptionNames = "fine, inter, regions, table_e, drop_row, x_min, law";

namespace {

using nlohmann::json;

double parse_number(const std::string& v, const std::string& shown) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(d))
    throw InputError(shown, shown + " '" + v.substr(0, 60) + "' is not a finite number");
  return d;
}

std::pair<double, double> checked_window(double lo, double hi, const std::string& shown,
                                         const std::string& as_given) {
  if (!(lo >= 0 && hi > lo))
    throw InputError(shown, shown + " " + as_given + ": need 0 <= LO < HI (mm)");
  return {lo, hi};
}

std::pair<double, double> parse_window(const std::string& v, const std::string& shown) {
  const auto c = v.find(':');
  if (c == std::string::npos)
    throw InputError(shown, shown + " '" + v.substr(0, 60) + "': expected LO:HI in mm, e.g. 0:0.25");
  return checked_window(parse_number(v.substr(0, c), shown), parse_number(v.substr(c + 1), shown),
                        shown, "'" + v + "'");
}

int checked_regions(long long n, const std::string& shown, const std::string& as_given) {
  if (n < 1 || n > 3) throw InputError(shown, shown + " " + as_given + ": allowed 1, 2 or 3");
  return static_cast<int>(n);
}

std::string checked_law(const std::string& law, const std::string& shown) {
  if (law != "auto" && law != "eq3_1" && law != "eq3_2" && law != "none")
    throw InputError(shown, shown + " '" + law.substr(0, 60) +
                                "' is not one of auto, eq3_1, eq3_2, none");
  return law;
}

double checked_mesh(double m, const std::string& shown) {
  if (!(std::isfinite(m) && m > 0))
    throw InputError(shown, shown + " " + json(m).dump() + ": must be a mesh size > 0 in mm");
  return m;
}

std::pair<double, double> json_window(const json& v, const std::string& at) {
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    throw InputError(at, at + " must be [lo, hi] in mm");
  return checked_window(v[0].get<double>(), v[1].get<double>(), at, v.dump());
}

double json_number(const json& v, const std::string& at) {
  if (!v.is_number()) throw InputError(at, at + " must be a number (mm)");
  return v.get<double>();
}

}  // namespace

bool is_fit_option(std::string_view name) {
  for (std::string_view n : {"fine", "inter", "regions", "table_e", "drop_row", "x_min", "law"})
    if (n == name) return true;
  return false;
}

bool set_fit_option(FitOptions& o, std::string_view name, const std::string& v,
                    const std::string& shown) {
  if (name == "fine") {
    o.fine_mm = parse_window(v, shown);
  } else if (name == "inter") {
    o.inter_mm = parse_window(v, shown);
  } else if (name == "regions") {
    if (v.size() != 1 || v[0] < '0' || v[0] > '9')
      throw InputError(shown, shown + " '" + v.substr(0, 60) + "': allowed 1, 2 or 3");
    o.regions = checked_regions(v[0] - '0', shown, "'" + v + "'");
  } else if (name == "table_e") {
    if (v == "none")
      o.table_e_mm.reset();
    else
      o.table_e_mm = parse_window(v, shown);
  } else if (name == "drop_row") {
    o.drop_rows_mm.push_back(checked_mesh(parse_number(v, shown), shown));
  } else if (name == "x_min") {
    o.x_min_mm = parse_number(v, shown);
    if (!(*o.x_min_mm > 0)) throw InputError(shown, shown + " '" + v + "': must be > 0 (mm)");
  } else if (name == "law") {
    o.law = checked_law(v, shown);
  } else {
    return false;
  }
  return true;
}

FitOptions fit_options_from_json(const json& a, const std::string& pointer) {
  FitOptions o;
  if (!a.is_object()) throw InputError(pointer, pointer + " must be an object");
  auto at = [&](const char* key) { return pointer + "/" + key; };
  if (a.contains("fit")) {
    if (!a["fit"].is_string()) throw InputError(at("fit"), at("fit") + " must be a string");
    o.law = checked_law(a["fit"].get<std::string>(), at("fit"));
  }
  if (a.contains("fine_mm")) o.fine_mm = json_window(a["fine_mm"], at("fine_mm"));
  if (a.contains("inter_mm")) o.inter_mm = json_window(a["inter_mm"], at("inter_mm"));
  if (a.contains("table_e_mm")) {
    if (a["table_e_mm"].is_null())
      o.table_e_mm.reset();
    else
      o.table_e_mm = json_window(a["table_e_mm"], at("table_e_mm"));
  }
  if (a.contains("regions")) {
    const json& r = a["regions"];
    if (!r.is_number_integer()) throw InputError(at("regions"), at("regions") + " must be 1, 2 or 3");
    o.regions = checked_regions(r.get<long long>(), at("regions"), r.dump());
  }
  if (a.contains("drop_rows_mm")) {
    if (!a["drop_rows_mm"].is_array())
      throw InputError(at("drop_rows_mm"), at("drop_rows_mm") + " must be an array of meshes in mm");
    for (std::size_t i = 0; i < a["drop_rows_mm"].size(); ++i) {
      const std::string ai = at("drop_rows_mm") + "/" + std::to_string(i);
      o.drop_rows_mm.push_back(checked_mesh(json_number(a["drop_rows_mm"][i], ai), ai));
    }
  }
  if (a.contains("x_min_mm")) {
    o.x_min_mm = json_number(a["x_min_mm"], at("x_min_mm"));
    if (!(*o.x_min_mm > 0)) throw InputError(at("x_min_mm"), at("x_min_mm") + " must be > 0 (mm)");
  }
  return o;
}

}  // namespace brisance::analysis
