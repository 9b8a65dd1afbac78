#pragma once
// The queryable columns of a stored result, taken from the result document (DESIGN §7), and the
// whitelist that every query filter and ordering is checked against.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace brisance::server {

struct ResultColumns {
  std::optional<std::int64_t> fragment_count;
  std::optional<double> largest_mass_fraction;
  std::optional<std::string> fit_selected;
  // fit parameters and their standard errors; exponents positive (n ∝ s^−α)
  std::optional<double> alpha, alpha_err, beta, beta_err, s_f, s_f_err, s_i, s_i_err, s_b, s_b_err;
  std::optional<double> r2, aicc;
  std::optional<double> wall_s, particle_steps_per_s, particle_steps;
  std::optional<std::int64_t> steps;
  /// The thesis's estimators (result `estimators`), in estimator_columns() order.
  std::vector<std::optional<double>> estimators;
};

/// A real column taken from one number of the result: the column name is the field's path
/// from `estimators` joined by '_' (e.g. fines_regression_alpha ← /estimators/fines_regression/
/// alpha).
struct EstimatorColumn {
  const char* name;
  const char* pointer;
};
const std::vector<EstimatorColumn>& estimator_columns();

/// Missing or non-numeric fields become NULL columns; a result without a fit is still stored.
ResultColumns extract_result_columns(const nlohmann::json& result);

enum class ColumnType { integer, real, text };
struct ResultColumnInfo {
  const char* query_name;  ///< name in /v1/results parameters (`min_alpha`, `order=alpha`)
  const char* sql_name;    ///< column in the results table
  ColumnType type;
};
/// Every column a /v1/results query may filter or order by. SQL is assembled only from these
/// sql_name literals; user text only ever reaches SQLite as a bound parameter.
const std::vector<ResultColumnInfo>& result_query_columns();
const ResultColumnInfo* find_result_column(const std::string& query_name);

}  // namespace brisance::server
