#pragma once
// GET /v1/results parameters → a checked query description. Parsing rejects anything not on the
// column whitelist, so the store builds SQL only from known column names and binds every value.
#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "server/result_columns.h"

namespace brisance::server {

struct ResultFilter {
  enum class Op { eq, ge, le };
  const ResultColumnInfo* column = nullptr;
  Op op = Op::eq;
  std::variant<std::int64_t, double, std::string> value;
};

struct ResultQuery {
  std::vector<ResultFilter> filters;
  const ResultColumnInfo* order = nullptr;  ///< nullptr: by job id
  bool descending = false;
  int limit = 100;
  std::int64_t offset = 0;
};

constexpr int kMaxResultLimit = 1000;

/// Throws brisance::InputError naming the parameter, its value and what is allowed.
/// `scene=box`, `fit=eq3_1`, `seed=1`, `min_alpha=1.2`, `max_r2=0.99`, `order=-alpha`
/// (leading '-' for descending), `limit=1..1000`, `offset>=0`.
ResultQuery parse_result_query(const std::multimap<std::string, std::string>& params);

}  // namespace brisance::server
