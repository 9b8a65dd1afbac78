#include "server/engine_hooks.h"

#include "engine/analysis/fit_api.h"
#include "engine/io/job_schema.h"
#include "engine/scene/scene_builder.h"

namespace brisance::server {

namespace {
// POST /fits options (already checked by the route) → the analysis options.
analysis::FitOptions fit_options(const nlohmann::json& o) {
  analysis::FitOptions f;
  auto window = [&](const char* key) -> std::optional<std::pair<double, double>> {
    if (!o.contains(key)) return std::nullopt;
    return std::make_pair(o[key][0].get<double>(), o[key][1].get<double>());
  };
  f.fine_mm = window("fine_mm");
  f.inter_mm = window("inter_mm");
  if (o.contains("x_min_mm")) f.x_min_mm = o["x_min_mm"].get<double>();
  if (o.contains("fit")) f.law = o["fit"].get<std::string>();
  return f;
}
}  // namespace

EngineHooks engine_hooks() {
  EngineHooks h;
  h.validate = [](const nlohmann::json& job) { return validate_job(job); };
  h.hash = [](const nlohmann::json& job) { return job_hash(job); };
  h.run = [](const nlohmann::json& job, const RunControl& control) {
    return run_job(job, control);
  };
  h.fit_sieve = [](const std::string& csv, const nlohmann::json& options) {
    return analysis::fit_sieve_text(csv, fit_options(options));
  };
  h.fit_ns = [](const nlohmann::json& n_s, const nlohmann::json& options) {
    return analysis::fit_ns_json(n_s, fit_options(options));
  };
  h.estimate_particles = [](const nlohmann::json& job) {
    return estimate_scene(job.at("scene")).particles;
  };
  h.estimate_work = [](const nlohmann::json& job) { return estimate_work(job); };
  h.plot_svg = [](const nlohmann::json& result) { return analysis::plot_svg(result); };
  return h;
}

}  // namespace brisance::server
