#include "server/result_columns.h"

#include <cmath>

namespace brisance::server {

namespace {
std::optional<double> number_at(const nlohmann::json& doc, const char* pointer) {
  nlohmann::json::json_pointer p(pointer);
  if (!doc.contains(p)) return std::nullopt;
  const auto& v = doc.at(p);
  if (!v.is_number()) return std::nullopt;
  double x = v.get<double>();
  if (!std::isfinite(x)) return std::nullopt;
  return x;
}
std::optional<std::int64_t> integer_at(const nlohmann::json& doc, const char* pointer) {
  auto x = number_at(doc, pointer);
  if (!x) return std::nullopt;
  return static_cast<std::int64_t>(*x);
}
}  // namespace

const std::vector<EstimatorColumn>& estimator_columns() {
  static const std::vector<EstimatorColumn> cols = {
      {"fines_regression_alpha", "/estimators/fines_regression/alpha"},
      {"fines_regression_alpha_err", "/estimators/fines_regression/alpha_err"},
      {"fines_regression_s_f", "/estimators/fines_regression/s_f"},
      {"fines_regression_weighted_alpha", "/estimators/fines_regression/weighted/alpha"},
      {"fines_regression_weighted_alpha_err", "/estimators/fines_regression/weighted/alpha_err"},
      {"mpf_eq3_crushing", "/estimators/mpf_eq3/crushing"},
      {"mpf_eq3_branching_merging", "/estimators/mpf_eq3/branching_merging"},
      {"mpf_eq3_boulders", "/estimators/mpf_eq3/boulders"},
      {"mpf_eq3_branching_merging_lt10", "/estimators/mpf_eq3/branching_merging_lt10"},
      {"mpf_eq3_r_max_mm", "/estimators/mpf_eq3/r_max_mm"},
      {"crushing_slope_beta", "/estimators/crushing_slope/beta"},
      {"crushing_slope_beta_err", "/estimators/crushing_slope/beta_err"},
  };
  return cols;
}

ResultColumns extract_result_columns(const nlohmann::json& r) {
  ResultColumns c;
  c.fragment_count = integer_at(r, "/fragments/count");
  c.largest_mass_fraction = number_at(r, "/fragments/largest_mass_fraction");
  if (r.contains("fit") && r["fit"].is_object() && r["fit"].contains("selected") &&
      r["fit"]["selected"].is_string())
    c.fit_selected = r["fit"]["selected"].get<std::string>();
  c.alpha = number_at(r, "/fit/alpha");
  c.alpha_err = number_at(r, "/fit/alpha_err");
  c.beta = number_at(r, "/fit/beta");
  c.beta_err = number_at(r, "/fit/beta_err");
  c.s_f = number_at(r, "/fit/s_f");
  c.s_f_err = number_at(r, "/fit/s_f_err");
  c.s_i = number_at(r, "/fit/s_i");
  c.s_i_err = number_at(r, "/fit/s_i_err");
  c.s_b = number_at(r, "/fit/s_b");
  c.s_b_err = number_at(r, "/fit/s_b_err");
  c.r2 = number_at(r, "/fit/r2");
  c.aicc = number_at(r, "/fit/aicc");
  c.wall_s = number_at(r, "/timing/wall_s");
  c.particle_steps_per_s = number_at(r, "/timing/particle_steps_per_s");
  c.steps = integer_at(r, "/timing/steps");
  c.particle_steps = number_at(r, "/timing/particle_steps");
  // Exact from the replicas' own counts; the rate × wall time product is only close.
  if (!c.particle_steps && r.contains("replicas") && r["replicas"].is_array() &&
      !r["replicas"].empty()) {
    double sum = 0;
    bool complete = true;
    for (const auto& rep : r["replicas"]) {
      auto n = number_at(rep, "/particles"), k = number_at(rep, "/steps");
      if (!n || !k) complete = false;
      else sum += *n * *k;
    }
    if (complete) c.particle_steps = sum;
  }
  if (!c.particle_steps && c.particle_steps_per_s && c.wall_s)
    c.particle_steps = *c.particle_steps_per_s * *c.wall_s;
  for (const auto& e : estimator_columns()) c.estimators.push_back(number_at(r, e.pointer));
  return c;
}

const std::vector<ResultColumnInfo>& result_query_columns() {
  static const std::vector<ResultColumnInfo> cols = {
      {"id", "job_id", ColumnType::integer},
      {"scene", "scene_kind", ColumnType::text},
      {"name", "job_name", ColumnType::text},
      {"seed", "seed", ColumnType::integer},
      {"spec_hash", "spec_hash", ColumnType::text},
      {"fit", "fit_selected", ColumnType::text},
      {"fragment_count", "fragment_count", ColumnType::integer},
      {"largest_mass_fraction", "largest_mass_fraction", ColumnType::real},
      {"alpha", "alpha", ColumnType::real},
      {"beta", "beta", ColumnType::real},
      {"s_f", "s_f", ColumnType::real},
      {"s_i", "s_i", ColumnType::real},
      {"s_b", "s_b", ColumnType::real},
      {"r2", "r2", ColumnType::real},
      {"wall_s", "wall_s", ColumnType::real},
      {"particle_steps_per_s", "particle_steps_per_s", ColumnType::real},
      {"created", "created_at", ColumnType::real},
  };
  static const std::vector<ResultColumnInfo> all = [] {
    std::vector<ResultColumnInfo> v = cols;
    for (const auto& e : estimator_columns()) v.push_back({e.name, e.name, ColumnType::real});
    return v;
  }();
  return all;
}

const ResultColumnInfo* find_result_column(const std::string& q) {
  for (const auto& c : result_query_columns())
    if (q == c.query_name) return &c;
  return nullptr;
}

}  // namespace brisance::server
