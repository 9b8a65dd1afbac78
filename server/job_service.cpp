#include "server/job_service.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "engine/common/error.h"
#include "server/api_error.h"
#include "server/json_body.h"

namespace brisance::server {

namespace {

ApiError not_found(std::int64_t id) {
  return ApiError(404, "not_found", "no job with id " + std::to_string(id));
}

void check_idempotency_key(const std::string& key) {
  bool ok = !key.empty() && key.size() <= 200;
  for (unsigned char c : key)
    if (c < 0x21 || c > 0x7e) ok = false;
  if (!ok)
    throw ApiError(400, "invalid_header",
                   "Idempotency-Key must be 1–200 visible ASCII characters", "Idempotency-Key");
}

std::string table_csv(const nlohmann::json& doc, const char* pointer, const char* header) {
  std::ostringstream out;
  out.precision(10);
  out << header << "\n";
  nlohmann::json::json_pointer p(pointer);
  if (doc.contains(p) && doc.at(p).is_array())
    for (const auto& row : doc.at(p))
      if (row.is_array() && row.size() >= 2 && row[0].is_number() && row[1].is_number())
        out << row[0].get<double>() << "," << row[1].get<double>() << "\n";
  return out.str();
}

// Counters grow past a million; the stream's default 6 significant digits would print
// 1.23457e+10 and hide their increments.
std::string prometheus_number(double x) {
  char buf[40];
  if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 9007199254740992.0)
    std::snprintf(buf, sizeof buf, "%.0f", x);
  else
    std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

void metric(std::ostringstream& out, const char* name, const char* type, const char* help) {
  out << "# HELP " << name << " " << help << "\n# TYPE " << name << " " << type << "\n";
}

}  // namespace

JobService::JobService(Store& store, WorkerPool& workers, EngineHooks engine, ServiceLimits limits)
    : store_(store), workers_(workers), engine_(std::move(engine)), limits_(limits) {}

Submission JobService::submit(const std::string& body,
                              const std::optional<std::string>& idempotency_key) {
  if (idempotency_key) check_idempotency_key(*idempotency_key);
  nlohmann::json job = parse_json_body(body);
  if (!job.is_object())
    throw ApiError(400, "invalid_job", "a job is a JSON object, got " + std::string(job.type_name()),
                   "");
  nlohmann::json valid;
  try {
    valid = engine_.validate(job);
    workers_.check_runnable(valid);
  } catch (const InputError& e) {
    throw ApiError(400, "invalid_job", e.what(), e.pointer());
  }
  if (limits_.max_particles > 0 && engine_.estimate_particles) {
    std::uint64_t n = 0;
    try {
      n = engine_.estimate_particles(valid);
    } catch (const InputError& e) {
      throw ApiError(400, "invalid_job", e.what(), e.pointer());
    }
    if (n > limits_.max_particles)
      throw ApiError(400, "too_many_particles",
                     "the scene would hold about " + std::to_string(n) +
                         " particles, above this service's limit of " +
                         std::to_string(limits_.max_particles) +
                         " (--max-particles); use larger particles or a smaller scene",
                     "/scene/particle_diameter_mm");
  }
  check_budget(valid);
  NewJob row;
  row.name = valid.value("name", "unnamed");
  row.spec_json = valid.dump();
  row.spec_hash = engine_.hash(valid);
  row.scene_kind = valid.contains("scene") ? valid["scene"].value("kind", "") : "";
  if (valid.contains("seed") && valid["seed"].is_number_integer())
    row.seed = valid["seed"].get<std::int64_t>();
  if (valid.contains("/run/t_end_us"_json_pointer) && valid["run"]["t_end_us"].is_number())
    row.t_end_us = valid["run"]["t_end_us"].get<double>();
  row.idempotency_key = idempotency_key;

  InsertOutcome out = store_.insert_job(row, limits_.max_queue);
  switch (out.kind) {
    case InsertOutcome::Kind::queue_full: {
      ApiError full(503, "queue_full",
                    "the queue holds " + std::to_string(limits_.max_queue) +
                        " jobs already (--max-queue); retry later");
      full.set_retry_after_s(30);
      throw full;
    }
    case InsertOutcome::Kind::key_conflict:
      throw ApiError(409, "idempotency_conflict",
                     "Idempotency-Key was used for job " + std::to_string(out.id) +
                         " with a different job document",
                     "Idempotency-Key");
    case InsertOutcome::Kind::existing:
    case InsertOutcome::Kind::created: break;
  }
  if (out.kind == InsertOutcome::Kind::created) workers_.notify();
  auto rec = store_.find_job(out.id);
  if (!rec) throw ApiError(500, "internal", "job " + std::to_string(out.id) + " vanished");
  return {*rec, out.kind == InsertOutcome::Kind::created};
}

void JobService::check_budget(const nlohmann::json& job) {
  const int replicas = job.value("replicas", 1);
  if (limits_.max_replicas > 0 && replicas > limits_.max_replicas)
    throw ApiError(400, "too_many_replicas",
                   "replicas = " + std::to_string(replicas) + " is above this service's limit of " +
                       std::to_string(limits_.max_replicas) +
                       " (--max-replicas); submit several jobs with different seeds instead",
                   "/replicas");
  if (!engine_.estimate_work || (limits_.max_particle_steps <= 0 && limits_.max_job_memory_bytes <= 0))
    return;
  WorkEstimate w;
  try {
    w = engine_.estimate_work(job);
  } catch (const InputError& e) {
    throw ApiError(400, "invalid_job", e.what(), e.pointer());
  }
  auto sci = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", x);
    return std::string(buf);
  };
  if (limits_.max_job_memory_bytes > 0 && w.memory_bytes > limits_.max_job_memory_bytes)
    throw ApiError(400, "too_much_memory",
                   "the run would need about " + sci(w.memory_bytes / (1 << 20)) + " MiB (" +
                       std::to_string(w.particles) + " particles, " + std::to_string(w.beams) +
                       " beams), above this service's limit of " +
                       sci(limits_.max_job_memory_bytes / (1 << 20)) +
                       " MiB per job (--max-job-memory); use larger particles or a smaller scene",
                   "/scene/particle_diameter_mm");
  if (limits_.max_particle_steps > 0 && w.particle_steps > limits_.max_particle_steps)
    throw ApiError(400, "too_much_work",
                   "the job would take about " + sci(w.particle_steps) + " particle-steps (" +
                       std::to_string(w.particles) + " particles × " + sci(w.steps) +
                       " steps of dt = " + sci(w.dt_s) + " s × " + std::to_string(w.replicas) +
                       " replica" + (w.replicas == 1 ? "" : "s") +
                       "), above this service's budget of " + sci(limits_.max_particle_steps) +
                       " per job (--max-particle-steps); shorten run.t_end_us, use larger "
                       "particles or a smaller scene, or fewer replicas",
                   "/run/t_end_us");
}

JobStatus JobService::status(std::int64_t id) {
  auto rec = store_.find_job(id);
  if (!rec) throw not_found(id);
  JobStatus st{*rec, std::nullopt};
  if (rec->state == JobState::running) st.live = workers_.live_progress(id);
  return st;
}

std::vector<JobRecord> JobService::list(const std::optional<std::string>& state,
                                        std::int64_t after_id, int limit) {
  std::optional<JobState> st;
  if (state) {
    st = parse_job_state(*state);
    if (!st)
      throw ApiError(400, "invalid_parameter",
                     "state='" + *state + "' is not one of queued, running, succeeded, failed, "
                     "cancelled", "state");
  }
  if (limit < 1 || limit > limits_.max_list_limit)
    throw ApiError(400, "invalid_parameter",
                   "limit must be from 1 to " + std::to_string(limits_.max_list_limit), "limit");
  return store_.list_jobs(st, after_id, limit);
}

JobRecord JobService::cancel(std::int64_t id) {
  switch (store_.request_cancel(id)) {
    case CancelOutcome::not_found: throw not_found(id);
    case CancelOutcome::already_final: {
      auto rec = store_.find_job(id);
      throw ApiError(409, "already_finished",
                     "job " + std::to_string(id) + " is " + to_string(rec->state) +
                         "; only queued or running jobs can be cancelled");
    }
    case CancelOutcome::requested: workers_.cancel_running(id); break;
    case CancelOutcome::cancelled: break;
  }
  return *store_.find_job(id);
}

nlohmann::json JobService::result(std::int64_t id) {
  auto rec = store_.find_job(id);
  if (!rec) throw not_found(id);
  if (rec->state != JobState::succeeded)
    throw ApiError(409, "no_result",
                   "job " + std::to_string(id) + " is " + to_string(rec->state) +
                       (rec->error ? " (" + *rec->error + ")" : std::string()) +
                       "; a result exists once it has succeeded");
  auto doc = store_.result_json(id);
  if (!doc) throw ApiError(500, "internal", "job " + std::to_string(id) + " has no result row");
  return nlohmann::json::parse(*doc);
}

std::string JobService::fsd_csv(std::int64_t id) {
  return table_csv(result(id), "/fragments/n_s", "s,n");
}
std::string JobService::mpf_csv(std::int64_t id) {
  return table_csv(result(id), "/fragments/mpf", "x_mm,fraction");
}
std::string JobService::plot_svg(std::int64_t id) { return engine_.plot_svg(result(id)); }

nlohmann::json JobService::query_results(const std::multimap<std::string, std::string>& params) {
  ResultQuery q;
  try {
    q = parse_result_query(params);
  } catch (const InputError& e) {
    throw ApiError(400, "invalid_parameter", e.what(), e.pointer());
  }
  nlohmann::json rows = store_.query_results(q);
  nlohmann::json out = {{"results", rows}, {"limit", q.limit}, {"offset", q.offset}};
  return out;
}

std::string JobService::metrics_text() {
  std::ostringstream out;
  auto counts = store_.count_by_state();
  metric(out, "brisance_jobs", "gauge", "Jobs in the store by state.");
  for (const auto& [state, n] : counts) out << "brisance_jobs{state=\"" << state << "\"} " << n << "\n";
  metric(out, "brisance_queue_length", "gauge", "Jobs waiting for a worker.");
  out << "brisance_queue_length " << counts["queued"] << "\n";
  metric(out, "brisance_queue_capacity", "gauge", "Queued jobs accepted before 503 (--max-queue).");
  out << "brisance_queue_capacity " << limits_.max_queue << "\n";
  metric(out, "brisance_workers_busy", "gauge", "Workers running a job in this process.");
  out << "brisance_workers_busy " << workers_.running_count() << "\n";
  Store::Totals t = store_.totals();
  metric(out, "brisance_job_run_seconds_total", "counter",
         "Wall seconds spent running jobs that have finished.");
  out << "brisance_job_run_seconds_total " << prometheus_number(t.run_s) << "\n";
  metric(out, "brisance_particle_steps_total", "counter",
         "Particle-steps simulated by jobs with a stored result.");
  out << "brisance_particle_steps_total " << prometheus_number(t.particle_steps) << "\n";
  metric(out, "brisance_results_total", "counter", "Stored results.");
  out << "brisance_results_total " << t.results << "\n";
  return out.str();
}

nlohmann::json JobService::health() {
  return {{"status", "ok"}, {"schema_version", store_.schema_version()},
          {"queued", store_.count_queued()}, {"running_here", workers_.running_count()}};
}

}  // namespace brisance::server
