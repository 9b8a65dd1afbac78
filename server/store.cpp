#include "server/store.h"

#include <variant>


namespace brisance::server {

namespace {

// Each entry moves the schema from version i to i+1; never edit an entry once released, append.
const std::vector<std::string>& migrations() {
  static const std::vector<std::string> m = {
      R"SQL(
CREATE TABLE jobs (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  name TEXT NOT NULL,
  spec_json TEXT NOT NULL,
  spec_hash TEXT NOT NULL,
  scene_kind TEXT NOT NULL,
  seed INTEGER,
  idempotency_key TEXT UNIQUE,
  state TEXT NOT NULL
    CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  attempts INTEGER NOT NULL DEFAULT 0,
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  progress REAL NOT NULL DEFAULT 0,
  simulated_us REAL NOT NULL DEFAULT 0,
  t_end_us REAL,
  eta_s REAL,
  particle_steps_per_s REAL,
  error TEXT,
  partial_json TEXT,
  created_at REAL NOT NULL,
  started_at REAL,
  finished_at REAL,
  run_s REAL
);
CREATE INDEX jobs_by_state ON jobs (state, id);
CREATE TABLE results (
  job_id INTEGER PRIMARY KEY REFERENCES jobs (id),
  scene_kind TEXT NOT NULL,
  job_name TEXT NOT NULL,
  seed INTEGER,
  spec_hash TEXT NOT NULL,
  fragment_count INTEGER,
  largest_mass_fraction REAL,
  fit_selected TEXT,
  alpha REAL, alpha_err REAL,
  beta REAL, beta_err REAL,
  s_f REAL, s_f_err REAL,
  s_i REAL, s_i_err REAL,
  s_b REAL, s_b_err REAL,
  r2 REAL,
  aicc REAL,
  wall_s REAL,
  steps INTEGER,
  particle_steps_per_s REAL,
  particle_steps REAL,
  result_json TEXT NOT NULL,
  created_at REAL NOT NULL
);
)SQL",
      // Version 2: the orderings /v1/results is asked for most (scene, then a fit parameter).
      R"SQL(
CREATE INDEX results_by_scene_alpha ON results (scene_kind, alpha);
CREATE INDEX results_by_alpha ON results (alpha);
)SQL",
      // Version 3: where each job's latest run ran, and the executor's handle of it.
      R"SQL(
ALTER TABLE jobs ADD COLUMN executor TEXT;
ALTER TABLE jobs ADD COLUMN executor_ref TEXT;
)SQL",
      // Version 4: the thesis's estimators (result_columns.cpp, estimator_columns()).
      R"SQL(
ALTER TABLE results ADD COLUMN fines_regression_alpha REAL;
ALTER TABLE results ADD COLUMN fines_regression_alpha_err REAL;
ALTER TABLE results ADD COLUMN fines_regression_s_f REAL;
ALTER TABLE results ADD COLUMN fines_regression_weighted_alpha REAL;
ALTER TABLE results ADD COLUMN fines_regression_weighted_alpha_err REAL;
ALTER TABLE results ADD COLUMN mpf_eq3_crushing REAL;
ALTER TABLE results ADD COLUMN mpf_eq3_branching_merging REAL;
ALTER TABLE results ADD COLUMN mpf_eq3_boulders REAL;
ALTER TABLE results ADD COLUMN mpf_eq3_branching_merging_lt10 REAL;
ALTER TABLE results ADD COLUMN mpf_eq3_r_max_mm REAL;
ALTER TABLE results ADD COLUMN crushing_slope_beta REAL;
ALTER TABLE results ADD COLUMN crushing_slope_beta_err REAL;
)SQL",
  };
  return m;
}

constexpr const char* kJobColumns =
    "id, name, spec_json, spec_hash, scene_kind, idempotency_key, state, attempts, "
    "cancel_requested, progress, simulated_us, t_end_us, eta_s, particle_steps_per_s, error, "
    "partial_json IS NOT NULL, created_at, started_at, finished_at, run_s, executor, executor_ref";

JobRecord read_job(const Statement& s) {
  JobRecord j;
  j.id = s.int64(0);
  j.name = s.text(1);
  j.spec_json = s.text(2);
  j.spec_hash = s.text(3);
  j.scene_kind = s.text(4);
  j.idempotency_key = s.opt_text(5);
  j.state = parse_job_state(s.text(6)).value_or(JobState::failed);
  j.attempts = static_cast<int>(s.int64(7));
  j.cancel_requested = s.int64(8) != 0;
  j.progress = s.real(9);
  j.simulated_us = s.real(10);
  j.t_end_us = s.opt_real(11);
  j.eta_s = s.opt_real(12);
  j.particle_steps_per_s = s.opt_real(13);
  j.error = s.opt_text(14);
  j.has_partial_result = s.int64(15) != 0;
  j.created_at_s = s.real(16);
  j.started_at_s = s.opt_real(17);
  j.finished_at_s = s.opt_real(18);
  j.run_s = s.opt_real(19);
  j.executor = s.opt_text(20);
  j.executor_ref = s.opt_text(21);
  return j;
}

std::string select_jobs(const std::string& tail) {
  return std::string("SELECT ") + kJobColumns + " FROM jobs " + tail;
}

}  // namespace

Store::Store(StoreOptions options) : options_(std::move(options)) {
  writer_ = std::make_unique<Connection>(options_.path, true, options_.busy_timeout_ms);
  migrate();
}

Store::~Store() = default;

int Store::latest_schema_version() { return static_cast<int>(migrations().size()); }

void Store::migrate() {
  std::lock_guard lock(write_mutex_);
  {
    auto s = writer_->prepare("PRAGMA journal_mode=WAL");
    if (!s.step() || s.text(0) != "wal")
      throw StoreError("cannot switch " + options_.path + " to WAL mode");
  }
  // FULL: a job acknowledged with 202 is on disk even if the machine loses power right after.
  writer_->exec("PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;");
  int version = 0;
  {
    auto s = writer_->prepare("PRAGMA user_version");
    s.step();
    version = static_cast<int>(s.int64(0));
  }
  const auto& m = migrations();
  if (version > static_cast<int>(m.size()))
    throw StoreError(options_.path + " has schema version " + std::to_string(version) +
                     ", newer than this build knows (" + std::to_string(m.size()) + ")");
  for (int v = version; v < static_cast<int>(m.size()); ++v) {
    Transaction tx(*writer_);
    writer_->exec(m[static_cast<std::size_t>(v)]);
    writer_->exec("PRAGMA user_version=" + std::to_string(v + 1));
    tx.commit();
  }
}

int Store::schema_version() {
  auto r = reader();
  auto s = r->prepare("PRAGMA user_version");
  s.step();
  return static_cast<int>(s.int64(0));
}

Store::ReaderLease::~ReaderLease() {
  std::lock_guard lock(store_.readers_mutex_);
  store_.idle_readers_.push_back(std::move(c_));
  store_.readers_cv_.notify_one();
}

Store::ReaderLease Store::reader() {
  std::unique_lock lock(readers_mutex_);
  for (;;) {
    if (!idle_readers_.empty()) {
      auto c = std::move(idle_readers_.back());
      idle_readers_.pop_back();
      return ReaderLease(*this, std::move(c));
    }
    if (open_readers_ < options_.reader_connections) {
      ++open_readers_;
      lock.unlock();
      try {
        auto c = std::make_unique<Connection>(options_.path, false, options_.busy_timeout_ms);
        c->exec("PRAGMA query_only=1");
        return ReaderLease(*this, std::move(c));
      } catch (...) {
        lock.lock();
        --open_readers_;
        throw;
      }
    }
    readers_cv_.wait(lock);
  }
}

InsertOutcome Store::insert_job(const NewJob& job, std::int64_t max_queued) {
  std::lock_guard lock(write_mutex_);
  Transaction tx(*writer_);
  if (job.idempotency_key) {
    auto s = writer_->prepare("SELECT id, spec_hash FROM jobs WHERE idempotency_key = ?1");
    s.bind(1, *job.idempotency_key);
    if (s.step()) {
      bool same = s.text(1) == job.spec_hash;
      return {same ? InsertOutcome::Kind::existing : InsertOutcome::Kind::key_conflict,
              s.int64(0)};
    }
  }
  {
    auto s = writer_->prepare("SELECT count(*) FROM jobs WHERE state = 'queued'");
    s.step();
    if (s.int64(0) >= max_queued) return {InsertOutcome::Kind::queue_full, 0};
  }
  auto s = writer_->prepare(
      "INSERT INTO jobs (name, spec_json, spec_hash, scene_kind, seed, idempotency_key, state, "
      "t_end_us, created_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, 'queued', ?7, ?8)");
  s.bind(1, job.name).bind(2, job.spec_json).bind(3, job.spec_hash).bind(4, job.scene_kind);
  s.bind(5, job.seed).bind(6, job.idempotency_key).bind(7, job.t_end_us).bind(8, now_unix_s());
  s.run();
  std::int64_t id = writer_->last_insert_id();
  tx.commit();
  return {InsertOutcome::Kind::created, id};
}

std::optional<JobRecord> Store::find_job(std::int64_t id) {
  auto r = reader();
  auto s = r->prepare(select_jobs("WHERE id = ?1"));
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_job(s);
}

std::vector<JobRecord> Store::list_jobs(std::optional<JobState> state, std::int64_t after_id,
                                        int limit) {
  auto r = reader();
  auto s = r->prepare(select_jobs("WHERE id > ?1 AND (?2 IS NULL OR state = ?2) ORDER BY id LIMIT ?3"));
  s.bind(1, after_id);
  if (state)
    s.bind(2, to_string(*state));
  else
    s.bind_null(2);
  s.bind(3, limit);
  std::vector<JobRecord> out;
  while (s.step()) out.push_back(read_job(s));
  return out;
}

std::optional<JobRecord> Store::claim_next(const std::string& executor) {
  std::lock_guard lock(write_mutex_);
  auto s = writer_->prepare(
      std::string("UPDATE jobs SET state = 'running', attempts = attempts + 1, started_at = ?1, "
                  "progress = 0, simulated_us = 0, eta_s = NULL, executor = ?2, executor_ref = NULL "
                  "WHERE id = (SELECT id FROM jobs WHERE state = 'queued' ORDER BY id LIMIT 1) "
                  "RETURNING ") + kJobColumns);
  s.bind(1, now_unix_s()).bind(2, executor);
  if (!s.step()) return std::nullopt;
  JobRecord j = read_job(s);
  s.run();
  return j;
}

void Store::set_executor_ref(std::int64_t id, const std::string& ref) {
  std::lock_guard lock(write_mutex_);
  auto s = writer_->prepare("UPDATE jobs SET executor_ref = ?2 WHERE id = ?1 AND state = 'running'");
  s.bind(1, id).bind(2, ref);
  s.run();
}

void Store::save_progress(std::int64_t id, double progress, double simulated_us,
                          std::optional<double> eta_s, std::optional<double> psps) {
  std::lock_guard lock(write_mutex_);
  auto s = writer_->prepare(
      "UPDATE jobs SET progress = ?2, simulated_us = ?3, eta_s = ?4, particle_steps_per_s = ?5 "
      "WHERE id = ?1 AND state = 'running'");
  s.bind(1, id).bind(2, progress).bind(3, simulated_us).bind(4, eta_s).bind(5, psps);
  s.run();
}

bool Store::finish_succeeded(std::int64_t id, const nlohmann::json& result, double run_s) {
  ResultColumns c = extract_result_columns(result);
  std::string doc = result.dump();
  double now = now_unix_s();
  std::lock_guard lock(write_mutex_);
  Transaction tx(*writer_);
  {
    auto s = writer_->prepare(
        "UPDATE jobs SET state = 'succeeded', progress = 1, finished_at = ?2, run_s = ?3, "
        "simulated_us = coalesce(t_end_us, simulated_us), "
        "error = NULL, eta_s = 0, particle_steps_per_s = coalesce(?4, particle_steps_per_s) "
        "WHERE id = ?1 AND state = 'running'");
    s.bind(1, id).bind(2, now).bind(3, run_s).bind(4, c.particle_steps_per_s);
    s.run();
    if (writer_->changes() != 1) return false;
  }
  // The estimator columns follow the fixed ones as ?23, ?24, ...
  static const std::string insert = [] {
    std::string names, values;
    int k = 23;
    for (const auto& e : estimator_columns()) {
      names += std::string(", ") + e.name;
      values += ", ?" + std::to_string(k++);
    }
    return "INSERT INTO results (job_id, scene_kind, job_name, seed, spec_hash, fragment_count, "
           "largest_mass_fraction, fit_selected, alpha, alpha_err, beta, beta_err, s_f, s_f_err, "
           "s_i, s_i_err, s_b, s_b_err, r2, aicc, wall_s, steps, particle_steps_per_s, "
           "particle_steps, result_json, created_at" + names + ") "
           "SELECT id, scene_kind, name, seed, spec_hash, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, "
           "?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22" + values +
           " FROM jobs WHERE id = ?1";
  }();
  auto s = writer_->prepare(insert);
  s.bind(1, id).bind(2, c.fragment_count).bind(3, c.largest_mass_fraction).bind(4, c.fit_selected);
  s.bind(5, c.alpha).bind(6, c.alpha_err).bind(7, c.beta).bind(8, c.beta_err);
  s.bind(9, c.s_f).bind(10, c.s_f_err).bind(11, c.s_i).bind(12, c.s_i_err);
  s.bind(13, c.s_b).bind(14, c.s_b_err).bind(15, c.r2).bind(16, c.aicc);
  s.bind(17, c.wall_s).bind(18, c.steps).bind(19, c.particle_steps_per_s);
  s.bind(20, c.particle_steps).bind(21, doc).bind(22, now);
  for (std::size_t k = 0; k < c.estimators.size(); ++k) s.bind(23 + static_cast<int>(k), c.estimators[k]);
  try {
    s.run();
  } catch (const ConstraintError&) {
    return false;  // a result for this job exists already; keep exactly one
  }
  tx.commit();
  return true;
}

void Store::finish_unsuccessful(std::int64_t id, JobState state, const std::string& reason,
                                const nlohmann::json& partial, double run_s) {
  std::lock_guard lock(write_mutex_);
  auto s = writer_->prepare(
      "UPDATE jobs SET state = ?2, error = ?3, partial_json = ?4, finished_at = ?5, run_s = ?6, "
      "eta_s = NULL WHERE id = ?1 AND state = 'running'");
  s.bind(1, id).bind(2, to_string(state)).bind(3, reason);
  if (partial.is_null())
    s.bind_null(4);
  else
    s.bind(4, partial.dump());
  s.bind(5, now_unix_s()).bind(6, run_s);
  s.run();
}

void Store::requeue_running(std::int64_t id) {
  std::lock_guard lock(write_mutex_);
  auto s = writer_->prepare(
      "UPDATE jobs SET state = 'queued', attempts = max(attempts - 1, 0), progress = 0, "
      "simulated_us = 0, eta_s = NULL, started_at = NULL WHERE id = ?1 AND state = 'running'");
  s.bind(1, id);
  s.run();
}

CancelOutcome Store::request_cancel(std::int64_t id) {
  std::lock_guard lock(write_mutex_);
  Transaction tx(*writer_);
  std::string state;
  {
    auto s = writer_->prepare("SELECT state FROM jobs WHERE id = ?1");
    s.bind(1, id);
    if (!s.step()) return CancelOutcome::not_found;
    state = s.text(0);
  }
  CancelOutcome out = CancelOutcome::already_final;
  if (state == "queued") {
    auto s = writer_->prepare(
        "UPDATE jobs SET state = 'cancelled', cancel_requested = 1, finished_at = ?2, "
        "error = 'cancelled while queued' WHERE id = ?1");
    s.bind(1, id).bind(2, now_unix_s());
    s.run();
    out = CancelOutcome::cancelled;
  } else if (state == "running") {
    auto s = writer_->prepare("UPDATE jobs SET cancel_requested = 1 WHERE id = ?1");
    s.bind(1, id);
    s.run();
    out = CancelOutcome::requested;
  }
  tx.commit();
  return out;
}

RecoveryReport Store::recover_interrupted(int max_attempts, const std::string& reattaching_executor) {
  std::lock_guard lock(write_mutex_);
  Transaction tx(*writer_);
  RecoveryReport r;
  double now = now_unix_s();
  // Runs with a stored handle are still going on elsewhere (Slurm): never touched here.
  const char* kInterrupted = "state = 'running' AND executor_ref IS NULL";
  {
    auto s = writer_->prepare(select_jobs("WHERE state = 'running' AND executor_ref IS NOT NULL ORDER BY id"));
    while (s.step()) {
      JobRecord j = read_job(s);
      if (!reattaching_executor.empty() && j.executor == reattaching_executor)
        r.reattach.push_back(std::move(j));
      else
        ++r.left_elsewhere;
    }
  }
  {
    auto s = writer_->prepare(std::string(
        "UPDATE jobs SET state = 'cancelled', finished_at = ?1, "
        "error = 'cancelled (the service stopped while the job was running)' WHERE ") +
        kInterrupted + " AND cancel_requested = 1");
    s.bind(1, now);
    s.run();
    r.cancelled = writer_->changes();
  }
  {
    // Only an in-process run can have taken the service down with it.
    auto s = writer_->prepare(std::string(
        "UPDATE jobs SET state = 'failed', finished_at = ?1, error = 'the service died while "
        "this job was running inside it, ' || attempts || ' times (limit ' || ?2 || '); not retried' "
        "WHERE ") + kInterrupted + " AND coalesce(executor, 'thread') = 'thread' AND attempts >= ?2");
    s.bind(1, now).bind(2, max_attempts);
    s.run();
    r.failed = writer_->changes();
  }
  {
    auto s = writer_->prepare(std::string(
        "UPDATE jobs SET state = 'queued', progress = 0, simulated_us = 0, eta_s = NULL, "
        "attempts = CASE WHEN coalesce(executor, 'thread') = 'thread' THEN attempts "
        "ELSE max(attempts - 1, 0) END WHERE ") + kInterrupted);
    s.run();
    r.requeued = writer_->changes();
  }
  tx.commit();
  return r;
}

std::map<std::string, std::int64_t> Store::count_by_state() {
  std::map<std::string, std::int64_t> out;
  for (JobState st : {JobState::queued, JobState::running, JobState::succeeded, JobState::failed,
                      JobState::cancelled})
    out[to_string(st)] = 0;
  auto r = reader();
  auto s = r->prepare("SELECT state, count(*) FROM jobs GROUP BY state");
  while (s.step()) out[s.text(0)] = s.int64(1);
  return out;
}

std::int64_t Store::count_queued() {
  auto r = reader();
  auto s = r->prepare("SELECT count(*) FROM jobs WHERE state = 'queued'");
  s.step();
  return s.int64(0);
}

Store::Totals Store::totals() {
  Totals t;
  auto r = reader();
  {
    auto s = r->prepare("SELECT coalesce(sum(run_s), 0) FROM jobs WHERE run_s IS NOT NULL");
    s.step();
    t.run_s = s.real(0);
  }
  auto s = r->prepare("SELECT coalesce(sum(particle_steps), 0), count(*) FROM results");
  s.step();
  t.particle_steps = s.real(0);
  t.results = s.int64(1);
  return t;
}

std::optional<std::string> Store::result_json(std::int64_t id) {
  auto r = reader();
  auto s = r->prepare("SELECT result_json FROM results WHERE job_id = ?1");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

std::optional<std::string> Store::partial_json(std::int64_t id) {
  auto r = reader();
  auto s = r->prepare("SELECT partial_json FROM jobs WHERE id = ?1");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return s.opt_text(0);
}

std::int64_t Store::result_rows_for(std::int64_t id) {
  auto r = reader();
  auto s = r->prepare("SELECT count(*) FROM results WHERE job_id = ?1");
  s.bind(1, id);
  s.step();
  return s.int64(0);
}

nlohmann::json Store::query_results(const ResultQuery& q) {
  struct OutColumn {
    const char* name;
    ColumnType type;
  };
  static const std::vector<OutColumn> kCols = [] {
    std::vector<OutColumn> v = {
      {"job_id", ColumnType::integer},         {"scene_kind", ColumnType::text},
      {"job_name", ColumnType::text},          {"seed", ColumnType::integer},
      {"spec_hash", ColumnType::text},         {"fit_selected", ColumnType::text},
      {"fragment_count", ColumnType::integer}, {"largest_mass_fraction", ColumnType::real},
      {"alpha", ColumnType::real},             {"alpha_err", ColumnType::real},
      {"beta", ColumnType::real},              {"beta_err", ColumnType::real},
      {"s_f", ColumnType::real},               {"s_f_err", ColumnType::real},
      {"s_i", ColumnType::real},               {"s_i_err", ColumnType::real},
      {"s_b", ColumnType::real},               {"s_b_err", ColumnType::real},
      {"r2", ColumnType::real},                {"aicc", ColumnType::real},
      {"wall_s", ColumnType::real},            {"steps", ColumnType::integer},
      {"particle_steps_per_s", ColumnType::real}, {"created_at", ColumnType::real}};
    for (const auto& e : estimator_columns()) v.push_back({e.name, ColumnType::real});
    return v;
  }();
  std::string sql = "SELECT ";
  for (std::size_t i = 0; i < std::size(kCols); ++i) sql += (i ? ", " : "") + std::string(kCols[i].name);
  sql += " FROM results WHERE 1 = 1";
  int n = 0;
  for (const auto& f : q.filters) {
    // Column names come from the whitelist (result_query_columns), never from the request.
    const char* op = f.op == ResultFilter::Op::eq   ? " = ?"
                     : f.op == ResultFilter::Op::ge ? " >= ?"
                                                    : " <= ?";
    sql += std::string(" AND ") + f.column->sql_name + op + std::to_string(++n);
  }
  if (q.order) {
    // NULLs (e.g. a result without a fit) sort last in either direction.
    sql += std::string(" ORDER BY (") + q.order->sql_name + " IS NULL), " + q.order->sql_name +
           (q.descending ? " DESC" : "") + ", job_id";
  } else {
    sql += q.descending ? " ORDER BY job_id DESC" : " ORDER BY job_id";
  }
  sql += " LIMIT ?" + std::to_string(n + 1) + " OFFSET ?" + std::to_string(n + 2);

  auto r = reader();
  auto s = r->prepare(sql);
  int i = 0;
  for (const auto& f : q.filters) {
    ++i;
    std::visit([&](const auto& v) { s.bind(i, v); }, f.value);
  }
  s.bind(n + 1, q.limit).bind(n + 2, q.offset);
  nlohmann::json rows = nlohmann::json::array();
  while (s.step()) {
    nlohmann::json row = nlohmann::json::object();
    for (int c = 0; c < static_cast<int>(std::size(kCols)); ++c) {
      const OutColumn& col = kCols[c];
      if (s.is_null(c))
        row[col.name] = nullptr;
      else if (col.type == ColumnType::integer)
        row[col.name] = s.int64(c);
      else if (col.type == ColumnType::text)
        row[col.name] = s.text(c);
      else
        row[col.name] = s.real(c);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace brisance::server
