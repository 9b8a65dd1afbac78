#include "server/fit_service.h"

#include <charconv>
#include <cmath>

#include "engine/analysis/fit_options.h"
#include "engine/common/error.h"
#include "server/api_error.h"
#include "server/http/http_message.h"
#include "server/json_body.h"

namespace brisance::server {

namespace {

using nlohmann::json;

// Query names that differ from the shared option names (kept from the first version of the API).
std::string option_name(const std::string& key) {
  if (key == "x_min_mm") return "x_min";
  if (key == "fit") return "law";
  if (key == "x_min" || key == "law") return "";  // the shared names, not the API's spellings
  return key;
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
  analysis::FitOptions options;
  std::string kind;
  for (const auto& [k, v] : params) {
    if (params.count(k) > 1 && k != "drop_row")
      throw ApiError(400, "invalid_parameter", "query parameter " + k + " is given more than once", k);
    if (k == "kind") {
      if (v != "sieve" && v != "ns")
        throw ApiError(400, "invalid_parameter", "kind='" + v + "' is not one of sieve, ns", k);
      kind = v;
      continue;
    }
    const std::string name = option_name(k);
    try {
      if (name.empty() || !analysis::set_fit_option(options, name, v, k))
        throw ApiError(400, "invalid_parameter",
                       "unknown query parameter '" + k +
                           "'; allowed: kind, fine, inter, regions, table_e, drop_row, x_min_mm, fit",
                       k);
    } catch (const InputError& e) {
      throw ApiError(400, "invalid_parameter", e.what(), k);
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
  if (kind == "ns")  // n(s) input has no meshes: sieve-only options are refused, not ignored
    for (const char* only : {"drop_row", "x_min_mm", "table_e"})
      if (params.count(only))
        throw ApiError(400, "invalid_parameter",
                       std::string(only) + " applies to sieving tables (kind=sieve) only", only);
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
