#include "engine/api/job_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <omp.h>
#include <sstream>
#include <unistd.h>

#include <tbb/task_arena.h>

#include "engine/analysis/fit_api.h"
#include "engine/analysis/fit_options.h"
#include "engine/api/bands.h"
#include "engine/api/disk_analysis.h"
#include "engine/api/fragment_table.h"
#include "engine/api/grinding_analysis.h"
#include "engine/api/load_factory.h"
#include "engine/api/rank_split.h"
#include "engine/api/replica_schedule.h"
#include "engine/api/run_files.h"
#include "engine/api/state_hash.h"
#include "engine/common/stage_monitor.h"
#include "engine/common/utc_time.h"
#include "engine/common/version.h"
#include "engine/io/atomic_file.h"
#include "engine/io/history.h"
#include "engine/io/job_applicability.h"
#include "engine/io/job_schema.h"
#include "engine/io/vtk_writer.h"
#include "engine/kernel/run_loop.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/loads/initial_velocity.h"
#include "engine/api/scene_source.h"

namespace brisance {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}
clock_type::time_point seconds_before_now(double s) {
  return clock_type::now() - std::chrono::duration_cast<clock_type::duration>(std::chrono::duration<double>(s));
}

std::string hex64(std::uint64_t v) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(v));
  return hex;
}

RunStatus status_from(const std::string& s) {
  for (RunStatus r : {RunStatus::completed, RunStatus::unstable, RunStatus::non_finite,
                      RunStatus::cancelled, RunStatus::interrupted})
    if (s == to_string(r)) return r;
  throw InputError("checkpoint", "unknown replica status \"" + s + "\" in the checkpoint");
}

struct ReplicaOutcome {
  json scene_summary;
  EnergyAccount energy;
  StableTimestep dt;
  double dt_s = 0;
  std::uint64_t steps = 0, particles = 0, broken = 0;
  double wall_s = 0;  // stepping (from the replica's first step to its last)
  double scene_build_s = 0;  // building the scene and finding dt_crit
  SceneSummary::StageTimes build_times;
  double timestep_s = 0;
  std::uint64_t state_hash = 0;
  RunOutcome run;
  json disk;  // disk scenes: radial cracks, crushed zone (engine/api/disk_analysis.h)
  json grinding;  // grinding loads: whole-body and half-body spin (grinding_analysis.h)

  json to_json() const {
    return {{"scene_summary", scene_summary},
            {"energy", energy.to_json()},
            {"dt", {dt.dt_crit_s, dt.omega_beams_rad_s, dt.omega_contact_rad_s, dt.lanczos_iterations,
                    dt.bond_damping_rate_per_s, dt.omega_beams_bound_rad_s, dt.omega_crushed_zone_rad_s}},
            {"dt_s", dt_s},
            {"steps", steps},
            {"particles", particles},
            {"broken", broken},
            {"wall_s", wall_s},
            {"scene_build_s", {scene_build_s, build_times.packing_s, build_times.beams_s, build_times.sort_s,
                               build_times.finish_s, timestep_s}},
            {"state_hash", state_hash},
            {"run", {{"status", to_string(run.status)}, {"reason", run.reason},
                     {"energy", run.energy.to_json()}, {"max_balance_error", run.max_balance_error}}},
            {"disk", disk},
            {"grinding", grinding}};
  }
  static ReplicaOutcome from_json(const json& j) {
    ReplicaOutcome o;
    o.scene_summary = j.at("scene_summary");
    o.energy = EnergyAccount::from_json(j.at("energy"));
    const json& dt = j.at("dt");
    o.dt.dt_crit_s = dt[0].get<double>();
    o.dt.omega_beams_rad_s = dt[1].get<double>();
    o.dt.omega_contact_rad_s = dt[2].get<double>();
    o.dt.lanczos_iterations = dt[3].get<int>();
    o.dt.bond_damping_rate_per_s = dt[4].get<double>();
    // Absent in older checkpoints.
    if (dt.size() > 5) o.dt.omega_beams_bound_rad_s = dt[5].get<double>();
    if (dt.size() > 6) o.dt.omega_crushed_zone_rad_s = dt[6].get<double>();
    o.dt_s = j.at("dt_s").get<double>();
    o.steps = j.at("steps").get<std::uint64_t>();
    o.particles = j.at("particles").get<std::uint64_t>();
    o.broken = j.at("broken").get<std::uint64_t>();
    o.wall_s = j.at("wall_s").get<double>();
    if (const auto b = j.find("scene_build_s"); b != j.end()) {  // absent in older checkpoints
      o.scene_build_s = (*b)[0].get<double>();
      o.build_times = {(*b)[1].get<double>(), (*b)[2].get<double>(), (*b)[3].get<double>(),
                       (*b)[4].get<double>()};
      o.timestep_s = (*b)[5].get<double>();
    }
    o.state_hash = j.at("state_hash").get<std::uint64_t>();
    const json& r = j.at("run");
    o.run.status = status_from(r.at("status").get<std::string>());
    o.run.reason = r.at("reason").get<std::string>();
    o.run.energy = EnergyAccount::from_json(r.at("energy"));
    o.run.max_balance_error = r.at("max_balance_error").get<double>();
    o.disk = j.at("disk");
    o.grinding = j.value("grinding", json());
    return o;
  }
};

/// What one replica hands to the run's shared record, which takes it in replica order. Run one
/// after another, the replica writes its history rows and warnings and checkpoints itself, and
/// this holds only its outcome and what the analysis accumulators take; run concurrently
/// ("deferred"), it holds those too, and on an interrupt the state a checkpoint saves.
struct ReplicaWork {
  ReplicaOutcome outcome;
  std::vector<std::vector<double>> history_rows;
  std::vector<std::pair<std::string, std::string>> warnings;  // warn_once(prefix, message)
  json vtk = nullptr;  // replica 0's snapshots, for the result's "vtk"
  bool analysed = false;  // rank 0 labelled the fragments: the fields below are set
  analysis::FragmentLabels labels;
  ParticleStore particles;
  std::vector<double> distance0_m, volumes_m3;
  /// A deferred replica stopped by RunControl::interrupt with an output folder: the checkpoint
  /// is written when the run takes this replica, i.e. when every replica before it is complete.
  struct Stop {
    Model model;
    SimulationState state;
    RunOutcome so_far;
    std::uint64_t fingerprint = 0;
    double replica_wall_s = 0;
    json vtk_entries = json::array(), vtk_result = nullptr;
  };
  std::unique_ptr<Stop> stop;
  std::exception_ptr error;  // deferred: what the replica threw, rethrown in replica order
};

/// One run of a job, possibly continued from a checkpoint. Holds what carries from replica to
/// replica and what a checkpoint must save besides the kernel's state.
class JobRunner {
 public:
  JobRunner(const json& job, const RunControl& control, std::optional<CheckpointContents> resume);
  json run();

 private:
  /// Runs replica `rep` on `threads` threads. `deferred`: concurrently with others, so it leaves
  /// the shared record alone (ReplicaWork).
  ReplicaWork run_replica(int rep, bool deferred, int threads);
  /// Takes a replica's work into the shared record; false when the run ends with it.
  bool commit(int rep, ReplicaWork& work);
  /// Runs phase.count replicas, phase.at_once at a time as OpenMP tasks, committing them in
  /// replica order. Returns the first replica not committed; `go_on` false when the run ended.
  int run_concurrently(const ReplicaPhase& phase, bool& go_on);
  bool stop_requested() const {
    return (control_.cancel && control_.cancel->load()) || (control_.interrupt && control_.interrupt->load());
  }
  bool save_checkpoint(int rep, const Model& model, const SimulationState& state, const RunOutcome& so_far,
                       std::uint64_t fingerprint, double dt_s, double replica_wall_s, const json& vtk_entries,
                       const json& vtk_result);
  void report_progress(const Simulation& s, int rep, std::uint64_t particles, double rep_wall_s,
                       bool force);
  void report_stage(int rep, const char* stage, double fraction);
  [[noreturn]] void cancelled_while_building(const Cancelled& c);
  void write_final_progress(const char* status);
  json result_document() const;
  void write_fragment_table(json& result) const;
  void event(EventLevel level, const std::string& message) const {
    std::lock_guard lock(event_mutex_);
    if (control_.on_event) control_.on_event(level, message);
  }
  /// One warning per run for each `prefix` (replicas repeat the first replica's numbers).
  void warn_once(const std::string& prefix, const std::string& message) {
    const bool warned = std::any_of(warnings_.begin(), warnings_.end(), [&](const json& w) {
      return w.get<std::string>().rfind(prefix, 0) == 0;
    });
    if (warned) return;
    warnings_.push_back(message);
    event(EventLevel::warning, message);
  }
  double wall_s() const { return seconds_since(wall0_); }

  const json& job_;
  const RunControl& control_;
  fs::path dir_;
  int threads_ = 1;
  Material material_;
  double t_end_s_ = 0, history_every_s_ = 0, checkpoint_every_s_ = 0, checkpoint_every_wall_s_ = 0;
  int replicas_ = 1;
  double dt_over_dt_crit_ = 0;  // the running replica's, for progress
  std::uint64_t seed_ = 0;
  std::optional<CheckpointContents> resume_;
  int first_replica_ = 0;
  RankSplit* split_ = nullptr;  // several MPI ranks: rank 0 alone writes files and the result
  bool root_ = true;

  std::vector<ReplicaOutcome> outcomes_;
  std::vector<std::uint64_t> sizes_;
  std::vector<double> volumes_;
  std::optional<BandAccumulator> bands_;
  std::uint64_t total_particle_steps_ = 0;
  History history_;
  std::optional<HistoryFile> history_file_;
  FragmentTable fragments_;     // DIR/fragments.csv
  json warnings_ = json::array();  // the result's "warnings"
  json vtk_ = nullptr;          // the result's "vtk"
  json decomposition_ = nullptr;  // a split run's ranks (RankPart::summary)
  json resumes_ = json::array();  // provenance: every resume of this run
  bool checkpoint_written_ = false;
  json last_checkpoint_ = nullptr;
  json progress_ = json::object();
  clock_type::time_point wall0_, last_progress_;
  // Concurrent replicas: each replica's done share (progress sums them), and who may touch what.
  std::vector<double> replica_fraction_;
  int resume_replica_ = -1;  // the replica the checkpoint continues (read by every task)
  std::atomic<int> abandon_above_{INT_MAX};  // a replica ended the run: later ones stop
  mutable std::mutex event_mutex_;  // on_event
  std::mutex progress_mutex_;  // on_progress, progress_, last_progress_, replica_fraction_, last_checkpoint_
  std::mutex commit_mutex_;  // the shared record: outcomes_, the accumulators, history_, warnings_, vtk_
};

JobRunner::JobRunner(const json& job, const RunControl& control, std::optional<CheckpointContents> resume)
    : job_(job), control_(control), dir_(control.output_dir), resume_(std::move(resume)),
      split_(control.ranks), root_(!split_ || split_->rank() == 0) {
  if (control.threads > 0) omp_set_num_threads(control.threads);
  threads_ = control.threads > 0 ? control.threads : omp_get_max_threads();
  material_ = material_from_job(job["material"]);
  const json& run = job["run"];
  t_end_s_ = run["t_end_us"].get<double>() * 1e-6;
  const double history_us = run["history_every_us"].get<double>();
  history_every_s_ = (history_us > 0 ? history_us : run["t_end_us"].get<double>() / 100) * 1e-6;
  checkpoint_every_s_ = run["checkpoint_every_us"].get<double>() * 1e-6;
  checkpoint_every_wall_s_ = run["checkpoint_every_wall_s"].get<double>();
  replicas_ = job["replicas"].get<int>();
  seed_ = job["seed"].get<std::uint64_t>();
  dt_over_dt_crit_ = run["dt_safety"].get<double>();
  bands_ = bands_for_job(job);  // refuses bad radii before any run
  wall0_ = last_progress_ = clock_type::now();
  replica_fraction_.assign(static_cast<std::size_t>(std::max(replicas_, 1)), 0.0);

  if (!resume_) {
    if (!dir_.empty()) {
      if (const std::size_t n = run_files::clear_outputs(dir_))
        event(EventLevel::info, "removed " + std::to_string(n) + " files an earlier run left in " + dir_.string());
      history_file_.emplace(dir_ / run_files::kHistory, history_);
    }
    return;
  }
  // Everything the checkpoint holds besides the current replica's kernel state.
  const json& st = resume_->run;
  first_replica_ = resume_replica_ = st.at("replica").get<int>();
  for (int r = 0; r < first_replica_ && r < replicas_; ++r) replica_fraction_[r] = 1.0;
  for (const auto& o : st.at("completed")) outcomes_.push_back(ReplicaOutcome::from_json(o));
  sizes_ = st.at("sizes").get<std::vector<std::uint64_t>>();
  volumes_ = st.at("volumes").get<std::vector<double>>();
  if (st.contains("fragment_table")) fragments_ = FragmentTable::from_json(st.at("fragment_table"));
  warnings_ = st.value("warnings", json::array());
  if (bands_ && !st.at("bands").is_null()) bands_->restore_sums(st.at("bands"));
  total_particle_steps_ = st.at("total_particle_steps").get<std::uint64_t>();
  history_ = History::from_rows_json(st.at("history"));
  vtk_ = st.at("vtk_result");
  resumes_ = st.at("resumes");
  wall0_ = seconds_before_now(st.at("wall_s").get<double>());
  const std::string writer = st.at("writer").get<std::string>();
  const std::string here = std::string(version()) + " git " + git_commit();
  if (writer != here)
    event(EventLevel::warning, "the checkpoint was written by brisance " + writer + ", resumed by " + here +
                                   ": if the kernel changed in between, the bits differ from an uninterrupted run");
  resumes_.push_back({{"replica", first_replica_}, {"step", resume_->simulation.steps},
                      {"t_us", resume_->simulation.time_s * 1e6}, {"utc", utc_timestamp()},
                      {"threads", threads_}, {"ranks", split_ ? split_->ranks() : 1}, {"writer", writer}});
  last_checkpoint_ = st.at("checkpoint");
  if (!dir_.empty()) history_file_.emplace(dir_ / run_files::kHistory, history_);
  std::ostringstream m;
  m << "resuming replica " << first_replica_ + 1 << "/" << replicas_ << " at step "
    << resume_->simulation.steps << " (t = " << resume_->simulation.time_s * 1e6 << " us of "
    << t_end_s_ * 1e6 << ")";
  event(EventLevel::info, m.str());
}

bool JobRunner::save_checkpoint(int rep, const Model& model, const SimulationState& state, const RunOutcome& so_far,
                                std::uint64_t fingerprint, double dt_s, double replica_wall_s,
                                const json& vtk_entries, const json& vtk_result) {
  const auto t0 = clock_type::now();
  json completed = json::array();
  for (const auto& o : outcomes_) completed.push_back(o.to_json());
  const json checkpoint = {{"step", state.steps}, {"t_us", state.time_s * 1e6},
                           {"replica", rep}, {"written_utc", utc_timestamp()}};
  json st = {{"writer", std::string(version()) + " git " + git_commit()},
             {"job", job_},
             {"job_hash", job_hash(job_)},
             {"replica", rep},
             {"scene_fingerprint", hex64(fingerprint)},
             {"dt_s", dt_s},
             {"completed", completed},
             {"sizes", sizes_},
             {"volumes", volumes_},
             {"fragment_table", fragments_.to_json()},
             {"warnings", warnings_},
             {"bands", bands_ ? bands_->sums() : json(nullptr)},
             {"total_particle_steps", total_particle_steps_},
             {"history", history_.rows_json()},
             {"vtk", vtk_entries},
             {"vtk_result", vtk_result},
             {"resumes", resumes_},
             {"wall_s", wall_s()},
             {"replica_wall_s", replica_wall_s},
             {"run_loop", {{"max_balance_error", so_far.max_balance_error}, {"energy", so_far.energy.to_json()}}},
             {"checkpoint", checkpoint}};
  const fs::path path = dir_ / run_files::kCheckpoint;
  try {
    write_checkpoint(path, st, model, state);
  } catch (const InputError& e) {
    event(EventLevel::warning, std::string("checkpoint not written (the previous one, if any, stays): ") + e.what());
    return false;
  }
  {
    std::lock_guard lock(progress_mutex_);
    last_checkpoint_ = checkpoint;
  }
  std::error_code ec;
  const auto bytes = fs::file_size(path, ec);
  std::ostringstream m;
  m.precision(4);
  m << "checkpoint at step " << state.steps << " (t = " << state.time_s * 1e6 << " us): "
    << double(bytes) / (1 << 20) << " MiB in " << seconds_since(t0) << " s";
  event(EventLevel::info, m.str());
  return true;
}

void JobRunner::report_progress(const Simulation& s, int rep, std::uint64_t particles,
                                double rep_wall_s, bool force) {
  if (!control_.on_progress && dir_.empty()) return;
  std::lock_guard lock(progress_mutex_);
  replica_fraction_[rep] = std::min(1.0, s.time_s() / t_end_s_);
  if (!force && seconds_since(last_progress_) < control_.progress_interval_s) return;
  last_progress_ = clock_type::now();
  Progress p;
  double done = 0;  // in replica order: with one replica at a time, (rep + its fraction)
  for (const double f : replica_fraction_) done += f;
  p.fraction = done / replicas_;
  p.simulated_us = s.time_s() * 1e6;
  p.t_end_us = t_end_s_ * 1e6;
  p.particle_steps_per_s = rep_wall_s > 0 ? double(s.steps()) * particles / rep_wall_s : 0;
  p.simulated_us_per_s = rep_wall_s > 0 ? p.simulated_us / rep_wall_s : 0;
  p.dt_over_dt_crit = dt_over_dt_crit_;
  p.broken_beams = s.broken_beams();
  p.step = s.steps();
  p.replica = rep;
  p.eta_s = p.fraction > 0 ? wall_s() * (1 - p.fraction) / p.fraction : 0;
  if (control_.on_progress) control_.on_progress(p);
  progress_ = {{"status", "running"},        {"pid", ::getpid()},
               {"replica", rep},             {"replicas", replicas_},
               {"step", p.step},             {"simulated_us", p.simulated_us},
               {"t_end_us", p.t_end_us},     {"fraction", p.fraction},
               {"broken_beams", p.broken_beams}, {"particle_steps_per_s", p.particle_steps_per_s},
               {"simulated_us_per_s", p.simulated_us_per_s}, {"dt_over_dt_crit", p.dt_over_dt_crit},
               {"eta_s", p.eta_s},           {"wall_s", wall_s()},
               {"checkpoint", last_checkpoint_}, {"updated_utc", utc_timestamp()}};
  if (!dir_.empty()) {
    try {
      run_files::write_progress(dir_, progress_);
    } catch (const InputError& e) {
      event(EventLevel::warning, std::string("progress.json not written: ") + e.what());
    }
  }
}

void JobRunner::report_stage(int rep, const char* stage, double fraction) {
  std::lock_guard lock(progress_mutex_);
  Progress p;
  double done = 0;
  for (const double f : replica_fraction_) done += f;
  p.fraction = done / replicas_;
  p.stage = stage;
  p.stage_fraction = fraction;
  p.t_end_us = t_end_s_ * 1e6;
  p.replica = rep;
  if (control_.on_progress) control_.on_progress(p);
  progress_ = {{"status", "running"},   {"pid", ::getpid()},
               {"replica", rep},        {"replicas", replicas_},
               {"stage", stage},        {"stage_fraction", fraction},
               {"fraction", p.fraction}, {"t_end_us", p.t_end_us},
               {"wall_s", wall_s()},    {"checkpoint", last_checkpoint_},
               {"updated_utc", utc_timestamp()}};
  if (!dir_.empty()) {
    try {
      run_files::write_progress(dir_, progress_);
    } catch (const InputError& e) {
      event(EventLevel::warning, std::string("progress.json not written: ") + e.what());
    }
  }
}

void JobRunner::cancelled_while_building(const Cancelled& c) {
  write_final_progress("cancelled");
  throw RunCancelled(c.what(), {{"status", "cancelled"}, {"error", "cancelled"}, {"timing", {{"wall_s", wall_s()}}}});
}

void JobRunner::write_final_progress(const char* status) {
  if (dir_.empty()) return;
  std::lock_guard lock(progress_mutex_);
  progress_["status"] = status;
  progress_["pid"] = ::getpid();
  progress_["wall_s"] = wall_s();
  progress_["checkpoint"] = std::string(status) == "interrupted" ? last_checkpoint_ : json(nullptr);
  progress_["updated_utc"] = utc_timestamp();
  try {
    run_files::write_progress(dir_, progress_);
  } catch (const InputError&) {
    // The result says how the run ended; progress.json is a convenience.
  }
}

ReplicaWork JobRunner::run_replica(int rep, bool deferred, int threads) {
  const bool resuming = rep == resume_replica_;
  ReplicaWork work;
  ReplicaOutcome& o = work.outcome;
  const auto warn = [&](const std::string& prefix, const std::string& message) {
    if (deferred)
      work.warnings.emplace_back(prefix, message);
    else
      warn_once(prefix, message);
  };
  SceneSummary summary;
  const Stopwatch build_watch;
  // The build's stages report through on_progress and progress.json; a cancel stops them. Over
  // several ranks every rank builds the scene and a stop must come at the same point on all of
  // them, so there only rank 0 reports and the build is not cancelled.
  const bool split_run = split_ && split_->ranks() > 1;
  const StageMonitor monitor(
      split_run ? nullptr : control_.cancel,
      [this, rep](const char* stage, double fraction) {
        if (root_) report_stage(rep, stage, fraction);
      },
      control_.progress_interval_s);
  Model model;
  try {
    // The builder's oneTBB work stays within the job's thread count.
    tbb::task_arena arena(threads);
    model = arena.execute([&] { return build_job_scene(job_, material_, seed_ + rep, &summary, monitor); });
  } catch (const Cancelled& c) {
    cancelled_while_building(c);
  }
  const std::uint64_t fingerprint = scene_fingerprint(model);
  o.scene_summary = summary.to_json();
  o.particles = model.particles.size();
  // Band membership is where a particle started: taken before the run moves it.
  const std::vector<double> distance0_m =
      bands_ && root_ ? axial_distances_m(model.particles) : std::vector<double>{};
  const bool grinding = job_["load"]["kind"] == "grinding";
  const double grinding_mid_m = grinding ? z_extent_mid_m(model.particles) : 0.0;
  std::optional<DiskRecorder> disk0;
  // The compressive measure records every bond of the whole lattice: one process only.
  if (job_["scene"]["kind"] == "disk" && root_)
    disk0.emplace(job_["scene"], model,
                  split_ ? 0.0 : job_["analysis"]["compressive_strength_MPa"].get<double>() * 1e6);
  const json& load = job_["load"];
  if (load["kind"] == "expansion") set_expansion_velocity(model.particles, load["strain_rate_per_s"].get<double>());

  Adjacency adj;
  adj.build(model.particles.size(), model.beams);
  const ContactParameters cp = ContactParameters::from(material_, summary.d_min_m);
  try {
    const Stopwatch timestep_watch;
    monitor.poll("timestep", 0.0);
    o.dt = stable_timestep(model, adj, cp.stiffness_N_m, cp.damping_ratio, monitor);
    o.timestep_s = timestep_watch.seconds();
  } catch (const Cancelled& c) {
    cancelled_while_building(c);
  }
  o.build_times = summary.times;
  o.scene_build_s = build_watch.seconds();
  const double dt_safety = job_["run"]["dt_safety"].get<double>();
  if (dt_safety > 1 && !job_["unsafe"].get<bool>()) {
    std::ostringstream m;
    m << "run.dt_safety = " << dt_safety << " gives dt = " << dt_safety * o.dt.dt_crit_s
      << " s, above dt_crit = " << o.dt.dt_crit_s
      << " s (the leapfrog diverges); allowed: <= 1, or set \"unsafe\": true";
    throw InputError("/run/dt_safety", m.str());
  }
  o.dt_s = dt_safety * o.dt.dt_crit_s;
  if (dt_safety > 1) {
    std::ostringstream m;
    m << "unsafe: run.dt_safety = " << dt_safety << " puts dt = " << o.dt_s << " s above the critical time step "
      << o.dt.dt_crit_s << " s, where the leapfrog is unstable; \"unsafe\": true allowed it, so check the "
      << "energy balance before trusting this result";
    warn("unsafe:", m.str());
  }
  if (o.dt.omega_crushed_zone_rad_s * o.dt_s > 2.0) {
    std::ostringstream m;
    m << "crushed zone: dt = " << o.dt_s << " s (run.dt_safety " << dt_safety
      << ") is above the stability limit of a densely crushed region, "
      << 2.0 / o.dt.omega_crushed_zone_rad_s << " s (" << 2.0 / (o.dt.omega_crushed_zone_rad_s * o.dt.dt_crit_s)
      << " dt_crit at this restitution): fully broken, confined particles may diverge; check the "
      << "energy balance, or lower run.dt_safety";
    warn("crushed zone:", m.str());
  }
  const std::uint64_t total = step_at(t_end_s_, o.dt_s);
  // Snapshots show the first packing only.
  std::optional<VtkSchedule> vtk = rep == 0 && control_.snapshots
                                       ? VtkSchedule::for_job(job_["output"], dir_, model, o.dt_s, t_end_s_)
                                       : std::nullopt;
  if (vtk && !resuming)
    for (const auto& w : vtk->warnings()) event(EventLevel::warning, w);
  // Over ranks every rank takes part in gathering the whole model for a snapshot (rank 0 alone
  // writes it), so every rank knows the snapshot steps.
  const bool snapshots = split_ ? split_->any(vtk.has_value()) : vtk.has_value();
  const std::vector<std::uint64_t> snapshot_steps =
      snapshots ? VtkSchedule::steps(job_["output"], o.dt_s, t_end_s_) : std::vector<std::uint64_t>{};

  SimulationSettings settings;
  settings.dt_s = o.dt_s;
  settings.neighbor_skin_m = job_["run"]["neighbor_skin_fraction"].get<double>() * summary.d_min_m;
  settings.compact_every_steps = job_["run"]["compact_every_steps"].get<int>();
  std::vector<std::unique_ptr<Load>> loads = job_loads(job_, model);
  if (split_) settings.contact_d_min_m = min_diameter_m(model.particles);
  if (resuming) {
    const json& st = resume_->run;
    if (st.at("scene_fingerprint").get<std::string>() != hex64(fingerprint) ||
        st.at("dt_s").get<double>() != o.dt_s)
      throw InputError("checkpoint",
                       "the scene rebuilt from the checkpoint's job differs from the one it saved "
                       "(another build of brisance, or a packing file that changed); it cannot be resumed");
    // The loads were built on the fresh scene (as the saved run's were); the saved particles
    // and beams replace it before it is split. Split, the halo wants only intact beams.
    model.particles = std::move(resume_->particles);
    model.beams = std::move(resume_->beams);
    if (split_) model.beams.compact();
  }
  // Over several ranks each keeps its part of the scene (and of the loads) from here on.
  std::unique_ptr<RankPart> part =
      split_ ? split_->split(model, loads, settings.neighbor_skin_m, settings.dt_s) : nullptr;
  Simulation sim(part ? part->model() : model, settings);
  if (part) sim.set_exchange(&part->exchange());
  for (auto& l : loads) sim.add_load(std::move(l));
  if (disk0)
    if (std::unique_ptr<Load> recorder = disk0->recorder()) sim.add_load(std::move(recorder));

  EverySchedule history_at(history_every_s_, o.dt_s, total, true);
  EverySchedule checkpoint_at(checkpoint_every_s_, o.dt_s, total, false);
  RunOutcome saved;
  const RunOutcome* resumed = nullptr;
  auto rep_t0 = clock_type::now();
  // Over ranks every rank agrees whether files are written (rank 0 alone holds the folder), and a
  // job that asks for checkpoints is refused if a load's state cannot be gathered.
  const bool files = split_ ? split_->any(!dir_.empty()) : !dir_.empty();
  if (part && files && (checkpoint_every_s_ > 0 || checkpoint_every_wall_s_ > 0))
    if (const std::string why = part->checkpoint_refusal(); !why.empty())
      throw InputError(checkpoint_every_s_ > 0 ? "/run/checkpoint_every_us" : "/run/checkpoint_every_wall_s",
                       "checkpoints over " + std::to_string(split_->ranks()) + " MPI ranks cannot gather " + why +
                           "; set it to 0 or run on one process");
  if (resuming) {
    const json& st = resume_->run;
    sim.restore(part ? part->scatter_state(std::move(resume_->simulation)) : std::move(resume_->simulation));
    saved.max_balance_error = st.at("run_loop").at("max_balance_error").get<double>();
    saved.energy = EnergyAccount::from_json(st.at("run_loop").at("energy"));
    resumed = &saved;
    rep_t0 = seconds_before_now(st.at("replica_wall_s").get<double>());
    history_at.resume_after(sim.steps());
    checkpoint_at.resume_after(sim.steps());
    if (vtk) vtk->resume(VtkSchedule::entries_from_json(st.at("vtk")), sim.steps());
    resume_.reset();
    resume_replica_ = -1;
  }

  RunLoopSettings loop;
  loop.t_end_s = t_end_s_;
  loop.max_energy_error = job_["run"]["max_energy_error"].get<double>();
  loop.check_every_steps = 50;
  loop.energy_wanted_at = [&](std::uint64_t step) { return history_at.due(step); };
  auto last_checkpoint = clock_type::now();
  // Over ranks a stop or a checkpoint must happen at the same step on every rank: the signals
  // and rank 0's wall clock are agreed on at each check, and acted on right after it.
  bool ranks_interrupted = false, ranks_wall_due = false;
  loop.on_check = [&](const Simulation& s, const EnergyAccount&) {
    const bool cancelled = control_.cancel && control_.cancel->load();
    if (split_ ? split_->any(cancelled) : cancelled) return false;
    if (deferred && rep > abandon_above_.load()) return false;  // an earlier replica ended the run
    if (split_) {
      ranks_interrupted = split_->any(control_.interrupt && control_.interrupt->load());
      ranks_wall_due = split_->any(root_ && checkpoint_every_wall_s_ > 0 &&
                                   seconds_since(last_checkpoint) >= checkpoint_every_wall_s_);
    }
    report_progress(s, rep, o.particles, seconds_since(rep_t0), s.steps() >= total);
    return true;
  };
  std::size_t next_snapshot =
      resuming ? std::upper_bound(snapshot_steps.begin(), snapshot_steps.end(), sim.steps()) - snapshot_steps.begin()
               : 0;
  loop.at_step = [&](Simulation& s, const RunOutcome& so_far) {
    const std::uint64_t step = s.steps();
    if (history_at.due(step)) {
      if (deferred) {
        work.history_rows.push_back(History::row(s, rep, wall_s(), !part));
      } else {
        history_.add(History::row(s, rep, wall_s(), !part));
        if (history_file_) history_file_->append(history_.rows().back());
      }
    }
    if (next_snapshot < snapshot_steps.size() && snapshot_steps[next_snapshot] == step) {
      ++next_snapshot;
      const auto t0 = clock_type::now();
      const Model whole = part ? part->gather() : Model{};
      if (vtk && vtk->at_step(part ? whole : model, step, s.time_s())) {
        std::ostringstream m;
        m.precision(4);
        m << "snapshot " << vtk->series().entries().back().file << " (t = " << s.time_s() * 1e6 << " us) in "
          << seconds_since(t0) << " s";
        event(EventLevel::info, m.str());
      }
    }
    const bool stop = (split_ ? ranks_interrupted : control_.interrupt && control_.interrupt->load()) && step < total;
    if (!files) return !stop;
    if (deferred) {
      // Whether this replica's state is the one to keep is known once the replicas before it
      // are complete; run concurrently, checkpoints are not scheduled (RunControl).
      if (stop)
        work.stop.reset(new ReplicaWork::Stop{model, s.state(), so_far, fingerprint, seconds_since(rep_t0),
                                              vtk ? vtk->entries_json() : json::array(),
                                              vtk ? vtk->to_json() : json(nullptr)});
      return !stop;
    }
    const bool wall_due =
        split_ ? ranks_wall_due
               : checkpoint_every_wall_s_ > 0 && seconds_since(last_checkpoint) >= checkpoint_every_wall_s_;
    if (stop || (step > 0 && step < total && (checkpoint_at.due(step) || wall_due))) {
      bool written = false;
      if (part) {
        // Every rank sends its share; rank 0 writes the one-process checkpoint.
        const Model whole = part->gather();
        const SimulationState state = part->gather_state(s.state());
        if (root_)
          written = save_checkpoint(rep, whole, state, so_far, fingerprint, o.dt_s, seconds_since(rep_t0),
                                    vtk ? vtk->entries_json() : json::array(), vtk ? vtk->to_json() : vtk_);
        written = split_->any(written);
        ranks_wall_due = false;
      } else {
        written = save_checkpoint(rep, model, s.state(), so_far, fingerprint, o.dt_s, seconds_since(rep_t0),
                                  vtk ? vtk->entries_json() : json::array(), vtk ? vtk->to_json() : vtk_);
      }
      if (stop) checkpoint_written_ = written;
      last_checkpoint = clock_type::now();
    }
    return !stop;
  };
  o.run = run_until(sim, loop, resumed);
  o.wall_s = seconds_since(rep_t0);
  o.energy = o.run.energy;
  o.steps = sim.steps();
  o.broken = sim.broken_beams();
  if (part) {
    // The analysis below runs on rank 0, on the whole model in the global order.
    model = part->gather();
    json decomposition = part->summary();
    if (root_) decomposition_ = std::move(decomposition);
    if (!root_) return work;
  }
  o.state_hash = state_hash(model.particles);
  if (vtk) {
    // A failed run's last state is worth a look; an interrupted one is continued by resume.
    const bool final = job_["output"].value("vtk_final", false);
    if (final && o.run.status != RunStatus::completed && o.run.status != RunStatus::interrupted)
      vtk->series().write(model, sim.steps(), sim.time_s());
    work.vtk = vtk->to_json();
  }
  if (disk0) o.disk = disk0->measure(model);
  if (grinding) o.grinding = body_spin(model.particles, 0, 0, grinding_mid_m).to_json();

  const Stopwatch label_watch;
  work.labels = analysis::label_fragments(model.particles.size(), model.beams.i.data(), model.beams.j.data(),
                                          model.beams.intact.data(), model.beams.size());
  if (part) decomposition_["final_gather"]["labelling_s"] = label_watch.seconds();
  work.volumes_m3.assign(work.labels.size.size(), 0.0);
  for (std::size_t i = 0; i < model.particles.size(); ++i) {
    const double r = model.particles.radius[i];
    work.volumes_m3[work.labels.fragment_of[i]] += 4.0 / 3.0 * M_PI * r * r * r;
  }
  work.distance0_m = std::move(distance0_m);
  work.particles = std::move(model.particles);
  work.analysed = true;
  return work;
}

bool JobRunner::commit(int rep, ReplicaWork& w) {
  for (auto& row : w.history_rows) {
    history_.add(std::move(row));
    if (history_file_) history_file_->append(history_.rows().back());
  }
  for (const auto& [prefix, message] : w.warnings) warn_once(prefix, message);
  if (w.stop) {
    // The replicas before this one are complete and in the record: the checkpoint holds them and
    // this replica's state, as one run after another would have saved it at this step.
    const ReplicaWork::Stop& st = *w.stop;
    checkpoint_written_ = save_checkpoint(rep, st.model, st.state, st.so_far, st.fingerprint, w.outcome.dt_s,
                                          st.replica_wall_s, st.vtk_entries,
                                          st.vtk_result.is_null() ? vtk_ : st.vtk_result);
    w.stop.reset();
  }
  if (!w.vtk.is_null()) vtk_ = std::move(w.vtk);
  if (w.analysed) {
    const ReplicaOutcome& o = w.outcome;
    total_particle_steps_ += o.steps * o.particles;
    if (bands_) add_packing(*bands_, w.distance0_m, w.particles, w.labels);
    fragments_.add(rep, w.labels, w.particles, material_.density_kg_m3);
    sizes_.insert(sizes_.end(), w.labels.size.begin(), w.labels.size.end());
    volumes_.insert(volumes_.end(), w.volumes_m3.begin(), w.volumes_m3.end());
    w.particles = ParticleStore{};
  }
  const bool completed = w.outcome.run.status == RunStatus::completed;
  if (completed) {
    std::lock_guard lock(progress_mutex_);
    replica_fraction_[rep] = 1.0;
  }
  outcomes_.push_back(std::move(w.outcome));
  return completed;
}

int JobRunner::run_concurrently(const ReplicaPhase& phase, bool& go_on) {
  const int end = phase.first + phase.count;
  std::atomic<int> next_start{phase.first};
  std::map<int, ReplicaWork> pending;  // finished, waiting for the replicas before them
  int next_commit = phase.first;
  bool ended = false;
  std::exception_ptr error;
  abandon_above_ = INT_MAX;
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(std::max(levels, 2));
  // One task for each share of the threads; each takes the lowest replica not yet started, so
  // replicas start in order and the lowest unfinished one is always running.
#pragma omp parallel num_threads(phase.at_once)
#pragma omp single
  for (int t = 0; t < phase.at_once; ++t) {
#pragma omp task default(shared)
    {
      omp_set_num_threads(phase.threads_each);
      for (;;) {
        const int r = next_start.fetch_add(1);
        // After a stop request, what was not started is left to the loop after this phase.
        if (r >= end || stop_requested() || r > abandon_above_.load()) break;
        ReplicaWork w;
        try {
          w = run_replica(r, true, phase.threads_each);
        } catch (...) {
          w.error = std::current_exception();
        }
        std::lock_guard lock(commit_mutex_);
        pending.emplace(r, std::move(w));
        for (auto it = pending.find(next_commit); !ended && it != pending.end(); it = pending.find(next_commit)) {
          try {
            if (it->second.error) std::rethrow_exception(it->second.error);
            ended = !commit(next_commit, it->second);
          } catch (...) {
            error = std::current_exception();
            ended = true;
          }
          if (ended) abandon_above_ = next_commit;
          pending.erase(it);
          ++next_commit;
        }
      }
    }
  }
  omp_set_max_active_levels(levels);
  if (error) std::rethrow_exception(error);
  go_on = !ended;
  return next_commit;
}

json JobRunner::result_document() const {
  json result;
  result["status"] = "succeeded";
  result["error"] = nullptr;
  // Only the fields that shaped this run: the echo, validated again, runs the same simulation.
  result["job"] = applicable_job(job_);
  result["provenance"] = {{"version", version()}, {"git_commit", git_commit()},
                          {"seed", seed_},        {"threads", threads_},
                          {"ranks", split_ ? split_->ranks() : 1},
                          {"job_hash", job_hash(job_)}};
  if (!resumes_.empty()) result["provenance"]["resumes"] = resumes_;
  const ReplicaOutcome& first = outcomes_.front();
  result["scene"] = first.scene_summary;
  result["dt_s"] = first.dt_s;
  result["dt_crit_s"] = first.dt.dt_crit_s;
  result["dt_over_dt_crit"] = first.dt_s / first.dt.dt_crit_s;
  result["stable_timestep"] = {{"omega_beams_rad_s", first.dt.omega_beams_rad_s},
                               {"omega_beams_bound_rad_s", first.dt.omega_beams_bound_rad_s},
                               {"omega_crushed_zone_rad_s", first.dt.omega_crushed_zone_rad_s},
                               {"omega_contact_rad_s", first.dt.omega_contact_rad_s},
                               {"bond_damping_rate_per_s", first.dt.bond_damping_rate_per_s},
                               {"lanczos_iterations", first.dt.lanczos_iterations}};
  // Energies and counts: the last replica's account; replicas are listed individually.
  result["energy"] = outcomes_.back().energy.to_json();
  result["energy"]["max_balance_error"] = outcomes_.back().run.max_balance_error;
  result["broken_beams"] = outcomes_.back().broken;
  json reps = json::array();
  std::uint64_t steps = 0;
  std::uint64_t combined_hash = 1469598103934665603ull;
  for (std::size_t k = 0; k < outcomes_.size(); ++k) {
    const auto& o = outcomes_[k];
    steps += o.steps;
    combined_hash = (combined_hash ^ o.state_hash) * 1099511628211ull;
    reps.push_back({{"seed", seed_ + k}, {"particles", o.particles}, {"steps", o.steps},
                    {"broken_beams", o.broken}, {"wall_s", o.wall_s},
                    {"energy_balance_error", o.energy.balance_error},
                    {"status", to_string(o.run.status)}});
    if (!o.disk.is_null()) reps.back()["disk"] = o.disk;
    if (!o.grinding.is_null()) reps.back()["grinding"] = o.grinding;
  }
  if (!first.disk.is_null()) result["disk"] = first.disk;
  if (!first.grinding.is_null()) result["grinding"] = first.grinding;
  result["replicas"] = reps;
  result["state_hash"] = hex64(combined_hash);
  const double wall = wall_s();
  double run_s = 0, scene_build_s = 0, timestep_s = 0, simulated_us = 0;
  SceneSummary::StageTimes stages;
  for (const auto& o : outcomes_) {
    run_s += o.wall_s;
    simulated_us += static_cast<double>(o.steps) * o.dt_s * 1e6;
    scene_build_s += o.scene_build_s;
    stages.packing_s += o.build_times.packing_s;
    stages.beams_s += o.build_times.beams_s;
    stages.sort_s += o.build_times.sort_s;
    stages.finish_s += o.build_times.finish_s;
    timestep_s += o.timestep_s;
  }
  result["timing"] = {{"wall_s", wall},
                      {"steps", steps},
                      {"particle_steps_per_s", wall > 0 ? total_particle_steps_ / wall : 0.0},
                      {"run_s", run_s},
                      {"scene_build_s", scene_build_s},
                      {"scene_build",
                       {{"packing_s", stages.packing_s},
                        {"beams_s", stages.beams_s},
                        {"sort_s", stages.sort_s},
                        {"finish_s", stages.finish_s},
                        {"timestep_s", timestep_s}}},
                      {"run_particle_steps_per_s", run_s > 0 ? total_particle_steps_ / run_s : 0.0},
                      {"simulated_us_per_s", wall > 0 ? simulated_us / wall : 0.0}};
  json analyzed = analysis::analyze_fragments(
      sizes_, volumes_, analysis::fit_options_from_json(job_["analysis"], "/analysis"));
  for (auto it = analyzed.begin(); it != analyzed.end(); ++it) result[it.key()] = it.value();
  if (bands_) result["bands"] = bands_->to_json();
  if (!vtk_.is_null()) result["vtk"] = vtk_;
  if (!decomposition_.is_null()) result["decomposition"] = decomposition_;
  result["history"] = history_.to_json();
  if (!warnings_.empty()) result["warnings"] = warnings_;
  return result;
}

void JobRunner::write_fragment_table(json& result) const {
  if (dir_.empty() || fragments_.size() == 0) return;
  try {
    AtomicFile f(dir_ / run_files::kFragments);
    f.write(fragments_.csv());
    f.commit();
    result["fragments"]["table_csv"] = run_files::kFragments;
  } catch (const InputError& e) {
    event(EventLevel::warning, std::string("fragments.csv not written: ") + e.what());
  }
}

json JobRunner::run() {
  // A checkpoint holds one replica's state: with checkpoints on schedule replicas run one after
  // another, so a crash loses at most one interval of one replica. A stop request runs what is
  // left one at a time, as that stops at the next step of the lowest replica not complete.
  const bool concurrent = control_.concurrent_replicas && !split_ && checkpoint_every_s_ <= 0 &&
                          checkpoint_every_wall_s_ <= 0;
  bool go_on = true;
  for (int rep = first_replica_; go_on && rep < replicas_;) {
    const ReplicaPhase phase = next_replica_phase(rep, replicas_, threads_, concurrent && !stop_requested());
    if (phase.at_once > 1) {
      rep = run_concurrently(phase, go_on);
    } else {
      ReplicaWork work = run_replica(rep, false, threads_);
      go_on = commit(rep, work);
      ++rep;
    }
  }
  if (!root_) {
    // Rank 0 writes the result; the others end with the same outcome.
    const RunOutcome& last = outcomes_.back().run;
    if (last.status == RunStatus::cancelled) throw RunCancelled("cancelled", json::object());
    if (last.status == RunStatus::interrupted) throw RunInterrupted(last.reason, json::object(), checkpoint_written_);
    if (last.status != RunStatus::completed) throw RunFailure(last.reason, json::object());
    return json::object();
  }
  json result = result_document();
  write_fragment_table(result);
  const RunOutcome& last = outcomes_.back().run;
  if (last.status == RunStatus::cancelled) {
    write_final_progress("cancelled");
    result["status"] = "cancelled";
    result["error"] = "cancelled";
    throw RunCancelled("cancelled", result);
  }
  if (last.status == RunStatus::interrupted) {
    write_final_progress("interrupted");
    std::string reason = last.reason;
    if (!checkpoint_written_) reason = "interrupted at step " + std::to_string(outcomes_.back().steps) + " (no checkpoint written)";
    result["status"] = "interrupted";
    result["error"] = reason;
    throw RunInterrupted(reason, result, checkpoint_written_);
  }
  if (last.status != RunStatus::completed) {
    write_final_progress("failed");
    result["status"] = "failed";
    result["error"] = last.reason;
    throw RunFailure(last.reason, result);
  }
  write_final_progress("completed");
  return result;
}

}  // namespace

json run_validated_job(const json& job, const RunControl& control, std::optional<CheckpointContents> resume) {
  JobRunner runner(job, control, std::move(resume));
  return runner.run();
}

}  // namespace brisance
