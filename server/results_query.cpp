#include "server/results_query.h"

#include <charconv>
#include <cmath>

#include "engine/common/error.h"

namespace brisance::server {

namespace {

double parse_number(const std::string& key, const std::string& v) {
  double x = 0;
  auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (v.empty() || ec != std::errc() || end != v.data() + v.size() || !std::isfinite(x))
    throw InputError(key, "query parameter " + key + "='" + v + "' is not a finite number");
  return x;
}

std::int64_t parse_integer(const std::string& key, const std::string& v, std::int64_t lo,
                           std::int64_t hi) {
  std::int64_t x = 0;
  auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (v.empty() || ec != std::errc() || end != v.data() + v.size() || x < lo || x > hi)
    throw InputError(key, "query parameter " + key + "='" + v + "' must be an integer in [" +
                              std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

// Free text is limited to what job names and scene kinds actually use; quotes, semicolons,
// comment markers and LIKE wildcards are refused (values are bound anyway; this keeps the
// API's answer to probing a clear 400 instead of an empty list).
void check_text(const std::string& key, const std::string& v) {
  bool ok = !v.empty() && v.size() <= 200;
  for (char c : v) {
    bool allowed = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                   c == ' ' || c == '_' || c == '.' || c == ',' || c == ':' || c == '=' ||
                   c == '+' || c == '(' || c == ')' || c == '/' || c == '-';
    if (!allowed) ok = false;
  }
  // "--" starts an SQL comment; refused even though it is harmless when bound.
  if (v.find("--") != std::string::npos) ok = false;
  if (!ok)
    throw InputError(key, "query parameter " + key + "='" + v +
                              "' may hold only letters, digits, space and _.,:=+-()/ "
                              "(1–200 characters)");
}

std::string allowed_names() {
  std::string s;
  for (const auto& c : result_query_columns()) {
    if (!s.empty()) s += ", ";
    s += c.query_name;
  }
  return s;
}

}  // namespace

ResultQuery parse_result_query(const std::multimap<std::string, std::string>& params) {
  ResultQuery q;
  for (auto it = params.begin(); it != params.end(); ++it) {
    const std::string& key = it->first;
    const std::string& v = it->second;
    if (params.count(key) > 1)
      throw InputError(key, "query parameter " + key + " is given more than once");
    if (key == "limit") {
      q.limit = static_cast<int>(parse_integer(key, v, 1, kMaxResultLimit));
    } else if (key == "offset") {
      q.offset = parse_integer(key, v, 0, 1'000'000'000);
    } else if (key == "order") {
      std::string name = v;
      if (!name.empty() && name[0] == '-') {
        q.descending = true;
        name.erase(0, 1);
      }
      q.order = find_result_column(name);
      if (!q.order)
        throw InputError(key, "order='" + v + "' is not a column; allowed (optionally with a "
                              "leading '-' for descending): " + allowed_names());
    } else if (key.rfind("min_", 0) == 0 || key.rfind("max_", 0) == 0) {
      const ResultColumnInfo* col = find_result_column(key.substr(4));
      if (!col || col->type == ColumnType::text)
        throw InputError(key, "unknown numeric filter " + key + "; min_/max_ take one of the "
                              "numeric columns of: " + allowed_names());
      ResultFilter f{col, key[1] == 'i' ? ResultFilter::Op::ge : ResultFilter::Op::le, 0.0};
      f.value = parse_number(key, v);
      q.filters.push_back(std::move(f));
    } else if (const ResultColumnInfo* col = find_result_column(key)) {
      ResultFilter f{col, ResultFilter::Op::eq, 0.0};
      if (col->type == ColumnType::text) {
        check_text(key, v);
        f.value = v;
      } else if (col->type == ColumnType::integer) {
        f.value = parse_integer(key, v, 0, INT64_MAX);
      } else {
        f.value = parse_number(key, v);
      }
      q.filters.push_back(std::move(f));
    } else {
      throw InputError(key, "unknown query parameter '" + key + "'; allowed: limit, offset, "
                            "order, min_X / max_X, and equality on: " + allowed_names());
    }
  }
  return q;
}

}  // namespace brisance::server
