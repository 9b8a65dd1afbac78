#include "server/fit_service.h"

#include <charconv>
#include <cmath>

#include "engine/common/error.h"
#include "server/api_error.h"
#include "server/http/http_message.h"
#include "server/json_body.h"

namespace brisance::server {

namespace {

using nlohmann::json;

std::pair<double, double> parse_window(const std::string& key, const std::string& v) {
  auto colon = v.find(':');
  auto num = [&](std::string_view t) {
    double x = 0;
    auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
    if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !std::isfinite(x) || x < 0)
      throw ApiError(400, "invalid_parameter",
                     key + "='" + v + "' must be LO:HI with numbers 0 <= LO < HI", key);
    return x;
  };
  if (colon == std::string::npos)
    throw ApiError(400, "invalid_parameter", key + "='" + v + "' must be LO:HI", key);
  std::string_view sv(v);
  double lo = num(sv.substr(0, colon)), hi = num(sv.substr(colon + 1));
  if (!(lo < hi))
    throw ApiError(400, "invalid_parameter", key + "='" + v + "' needs LO < HI", key);
  return {lo, hi};
}

std::size_t data_rows(const std::string& csv) {
  std::size_t rows = 0;
  bool blank = true;
  for (char c : csv) {
    if (c == '\n') {
      rows += !blank;
      blank = true;
    } else if (c != '\r' && c != ' ' && c != '\t') {
      blank = false;
    }
  }
  rows += !blank;
  return rows > 0 ? rows - 1 : 0;  // the header
}

void check_rows(std::size_t rows, std::size_t max_rows, const char* pointer) {
  if (rows > max_rows)
    throw ApiError(400, "too_many_rows",
                   "the table has " + std::to_string(rows) + " rows; this service fits at most " +
                       std::to_string(max_rows) + " (--max-fit-rows)",
                   pointer);
}

}  // namespace

json FitService::fit(const std::string& body, const std::string& content_type,
                     const std::multimap<std::string, std::string>& params) {
  json options = json::object();
  std::string kind;
  for (const auto& [k, v] : params) {
    if (params.count(k) > 1)
      throw ApiError(400, "invalid_parameter", "query parameter " + k + " is given more than once", k);
    if (k == "fine") {
      auto w = parse_window(k, v);
      options["fine_mm"] = {w.first, w.second};
    } else if (k == "inter") {
      auto w = parse_window(k, v);
      options["inter_mm"] = {w.first, w.second};
    } else if (k == "x_min_mm") {
      double x = 0;
      auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
      if (v.empty() || ec != std::errc() || end != v.data() + v.size() || !(x > 0) || !std::isfinite(x))
        throw ApiError(400, "invalid_parameter", "x_min_mm='" + v + "' must be a number > 0", k);
      options["x_min_mm"] = x;
    } else if (k == "fit") {
      if (v != "auto" && v != "eq3_1" && v != "eq3_2" && v != "none")
        throw ApiError(400, "invalid_parameter",
                       "fit='" + v + "' is not one of auto, eq3_1, eq3_2, none", k);
      options["fit"] = v;
    } else if (k == "kind") {
      if (v != "sieve" && v != "ns")
        throw ApiError(400, "invalid_parameter", "kind='" + v + "' is not one of sieve, ns", k);
      kind = v;
    } else {
      throw ApiError(400, "invalid_parameter",
                     "unknown query parameter '" + k + "'; allowed: kind, fine, inter, x_min_mm, fit",
                     k);
    }
  }
  const std::string type = media_type(content_type);
  if (!type.empty() && type != "text/csv" && type != "text/plain" && type != "application/json")
    throw ApiError(415, "unsupported_media_type",
                   "Content-Type '" + content_type.substr(0, 100) +
                       "' is not accepted; send text/csv (a sieving table mesh_mm,mpf_percent) or "
                       "application/json ({\"n_s\": [[s, n], ...]})",
                   "Content-Type");
  if (kind.empty()) kind = type == "application/json" ? "ns" : "sieve";
  const std::size_t max_rows = runner_.limits().max_rows;
  try {
    if (kind == "sieve") {
      check_rows(data_rows(body), max_rows, "");
      return runner_.run([&] { return engine_.fit_sieve(body, options); });
    }
    json doc = parse_json_body(body);
    if (!doc.is_object() || !doc.contains("n_s"))
      throw ApiError(400, "invalid_fit_input", "expected {\"n_s\": [[s, n], ...]}", "/n_s");
    for (const auto& [k, v] : doc.items())
      if (k != "n_s")
        throw ApiError(400, "invalid_fit_input", "unknown field '" + k + "'; only n_s is read",
                       "/" + k);
    if (doc["n_s"].is_array()) check_rows(doc["n_s"].size(), max_rows, "/n_s");
    return runner_.run([&] { return engine_.fit_ns(doc["n_s"], options); });
  } catch (const InputError& e) {
    throw ApiError(400, "invalid_fit_input", e.what(), e.pointer());
  }
}

}  // namespace brisance::server
