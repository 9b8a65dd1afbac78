#include "server/engine_hooks.h"

#include "engine/analysis/fit_api.h"
#include "engine/io/job_schema.h"
#include "engine/scene/scene_builder.h"

namespace brisance::server {

EngineHooks engine_hooks() {
  EngineHooks h;
  h.validate = [](const nlohmann::json& job) { return validate_job(job); };
  h.hash = [](const nlohmann::json& job) { return job_hash(job); };
  h.run = [](const nlohmann::json& job, const RunControl& control) {
    return run_job(job, control);
  };
  h.fit_sieve = [](const std::string& csv, const analysis::FitOptions& options) {
    return analysis::fit_sieve_text(csv, options);
  };
  h.fit_ns = [](const nlohmann::json& n_s, const analysis::FitOptions& options) {
    return analysis::fit_ns_json(n_s, options);
  };
  h.estimate_particles = [](const nlohmann::json& job) {
    return estimate_scene(job.at("scene")).particles;
  };
  h.estimate_work = [](const nlohmann::json& job) { return estimate_work(job); };
  h.plot_svg = [](const nlohmann::json& result) { return analysis::plot_svg(result); };
  return h;
}

}  // namespace brisance::server
