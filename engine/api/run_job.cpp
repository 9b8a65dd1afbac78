#include "engine/api/run_job.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <omp.h>
#include <optional>
#include <sstream>

#include "engine/analysis/fit_api.h"
#include "engine/api/bands.h"
#include "engine/api/disk_analysis.h"
#include "engine/api/load_factory.h"
#include "engine/api/rank_split.h"
#include "engine/api/state_hash.h"
#include "engine/api/work_estimate.h"
#include "engine/common/version.h"
#include "engine/io/job_schema.h"
#include "engine/io/vtk_writer.h"
#include "engine/kernel/run_loop.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/loads/initial_velocity.h"
#include "engine/scene/scene_builder.h"

namespace brisance {

namespace {

using json = nlohmann::json;
using clock_type = std::chrono::steady_clock;

analysis::FitOptions fit_options_from(const json& a) {
  analysis::FitOptions o;
  o.law = a["fit"].get<std::string>();
  if (a.contains("fine_mm")) o.fine_mm = {{a["fine_mm"][0].get<double>(), a["fine_mm"][1].get<double>()}};
  if (a.contains("inter_mm"))
    o.inter_mm = {{a["inter_mm"][0].get<double>(), a["inter_mm"][1].get<double>()}};
  return o;
}

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * page : 0.0;
}

void check_memory(const json& job) {
  const SceneEstimate e = estimate_scene(job["scene"]);
  const auto max_particles = job["limits"]["max_particles"].get<std::uint64_t>();
  if (e.particles > max_particles) {
    std::ostringstream m;
    m << "the scene would hold about " << e.particles << " particles, above limits.max_particles = "
      << max_particles << "; use larger particles or a smaller scene";
    throw InputError("/scene/particle_diameter_mm", m.str());
  }
  const double need = estimate_run_bytes(e);
  const double limit = job["limits"]["memory_fraction"].get<double>() * physical_memory_bytes();
  if (limit > 0 && need > limit) {
    std::ostringstream m;
    m.precision(3);
    m << "the scene needs an estimated " << need / (1 << 30) << " GiB (" << e.particles
      << " particles, " << e.beams << " beams), above the limit of " << limit / (1 << 30)
      << " GiB (limits.memory_fraction × RAM); use larger particles or a smaller scene";
    throw InputError("/scene", m.str());
  }
}

struct ReplicaOutcome {
  json scene_summary;
  EnergyAccount energy;
  StableTimestep dt;
  double dt_s = 0;
  std::uint64_t steps = 0, particles = 0, broken = 0;
  double wall_s = 0;
  std::uint64_t state_hash = 0;
  RunOutcome run;
  json disk;  // disk scenes: radial cracks, crushed zone (engine/api/disk_analysis.h)
};

}  // namespace

Material material_from_job(const json& m) {
  Material out;
  out.E_Pa = m["E_GPa"].get<double>() * 1e9;
  out.nu = m["nu"].get<double>();
  out.density_kg_m3 = m["density_kg_m3"].get<double>();
  out.strain_threshold = m["strain_threshold"].get<double>();
  out.bending_factor = m["bending_factor"].get<double>();
  out.weak_fraction = m["weak_fraction"].get<double>();
  out.weak_stiffness_factor = m["weak_stiffness_factor"].get<double>();
  out.restitution = m["restitution"].get<double>();
  out.friction = m["friction"].get<double>();
  out.damping_per_s = m["damping_per_us"].get<double>() * 1e6;
  out.bond_damping_per_s = m["bond_damping_per_us"].get<double>() * 1e6;
  out.contact_stiffness_factor = m["contact_stiffness_factor"].get<double>();
  return out;
}

json run_job(const json& job_in, const RunControl& control) {
  const json job = validate_job(job_in);
  check_memory(job);
  if (control.threads > 0) omp_set_num_threads(control.threads);
  const int threads = control.threads > 0 ? control.threads : omp_get_max_threads();
  const Material material = material_from_job(job["material"]);
  const json& run = job["run"];
  const double t_end_s = run["t_end_us"].get<double>() * 1e-6;
  const double dt_safety = run["dt_safety"].get<double>();
  const bool unsafe = job["unsafe"].get<bool>();
  const int replicas = job["replicas"].get<int>();
  const auto seed = job["seed"].get<std::uint64_t>();
  const auto wall0 = clock_type::now();

  json result;
  result["status"] = "succeeded";
  result["error"] = nullptr;
  result["job"] = job;
  RankSplit* const split = control.ranks;
  const bool root = !split || split->rank() == 0;
  result["provenance"] = {{"version", version()}, {"git_commit", git_commit()},
                          {"seed", seed},         {"threads", threads},
                          {"ranks", split ? split->ranks() : 1},
                          {"job_hash", job_hash(job)}};

  std::vector<std::uint64_t> sizes;
  std::vector<double> volumes;
  std::vector<ReplicaOutcome> outcomes;
  std::uint64_t total_particle_steps = 0;
  auto last_progress = clock_type::now();
  std::optional<BandAccumulator> bands = bands_for_job(job);  // refuses bad radii before any run

  for (int rep = 0; rep < replicas; ++rep) {
    ReplicaOutcome o;
    SceneSummary summary;
    Model model = build_scene(job["scene"], material, seed + rep, &summary);
    o.scene_summary = summary.to_json();
    o.particles = model.particles.size();
    // Band membership is where a particle started: taken before the run moves it.
    const std::vector<double> distance0_m =
        bands && root ? axial_distances_m(model.particles) : std::vector<double>{};
    std::optional<DiskRecorder> disk0;
    if (job["scene"]["kind"] == "disk" && root) disk0.emplace(job["scene"], model);
    // Snapshots show the first packing only.
    std::optional<VtkSchedule> vtk = rep == 0 && root
                                         ? VtkSchedule::for_job(job["output"], control.output_dir, model)
                                         : std::nullopt;
    const json& load = job["load"];
    if (load["kind"] == "expansion")
      set_expansion_velocity(model.particles, load["strain_rate_per_s"].get<double>());

    Adjacency adj;
    adj.build(model.particles.size(), model.beams);
    const ContactParameters cp = ContactParameters::from(material, summary.d_min_m);
    o.dt = stable_timestep(model, adj, cp.stiffness_N_m);
    if (dt_safety > 1 && !unsafe) {
      std::ostringstream m;
      m << "run.dt_safety = " << dt_safety << " gives dt = " << dt_safety * o.dt.dt_crit_s
        << " s, above dt_crit = " << o.dt.dt_crit_s
        << " s (the leapfrog diverges); allowed: <= 1, or set \"unsafe\": true";
      throw InputError("/run/dt_safety", m.str());
    }
    o.dt_s = dt_safety * o.dt.dt_crit_s;
    SimulationSettings settings;
    settings.dt_s = o.dt_s;
    settings.neighbor_skin_m = run["neighbor_skin_fraction"].get<double>() * summary.d_min_m;
    settings.compact_every_steps = run["compact_every_steps"].get<int>();
    std::vector<std::unique_ptr<Load>> loads = job_loads(job, model);
    if (split) settings.contact_d_min_m = min_diameter_m(model.particles);
    // Over several ranks each keeps its part of the scene (and of the loads) from here on.
    std::unique_ptr<RankPart> part =
        split ? split->split(model, loads, settings.neighbor_skin_m, settings.dt_s) : nullptr;
    Simulation sim(part ? part->model() : model, settings);
    if (part) sim.set_exchange(&part->exchange());
    for (auto& l : loads) sim.add_load(std::move(l));

    const auto rep_t0 = clock_type::now();
    RunLoopSettings loop;
    loop.t_end_s = t_end_s;
    loop.max_energy_error = run["max_energy_error"].get<double>();
    loop.check_every_steps = 50;
    const double interval_s = control.progress_interval_s;
    loop.on_check = [&](const Simulation& s, const EnergyAccount&) {
      const bool cancelled = control.cancel && control.cancel->load();
      if (split ? split->any(cancelled) : cancelled) return false;
      if (part) {
        // Snapshots need the whole model: gathered to rank 0 when one is due.
        if (split->any(vtk && vtk->due(s.time_s()))) {
          const Model whole = part->gather();
          if (vtk) vtk->on_check(whole, s.steps(), s.time_s());
        }
      } else if (vtk) {
        vtk->on_check(model, s.steps(), s.time_s());
      }
      const auto now = clock_type::now();
      if (control.on_progress &&
          (std::chrono::duration<double>(now - last_progress).count() >= interval_s ||
           s.time_s() >= t_end_s * (1 - 1e-12))) {
        last_progress = now;
        Progress p;
        const double rep_fraction = std::min(1.0, s.time_s() / t_end_s);
        p.fraction = (rep + rep_fraction) / replicas;
        p.simulated_us = s.time_s() * 1e6;
        p.t_end_us = t_end_s * 1e6;
        const double wall = std::chrono::duration<double>(now - rep_t0).count();
        p.particle_steps_per_s = wall > 0 ? double(s.steps()) * o.particles / wall : 0;
        p.broken_beams = s.broken_beams();
        p.step = s.steps();
        p.replica = rep;
        const double total_wall = std::chrono::duration<double>(now - wall0).count();
        p.eta_s = p.fraction > 0 ? total_wall * (1 - p.fraction) / p.fraction : 0;
        control.on_progress(p);
      }
      return true;
    };
    o.run = run_until(sim, loop);
    o.wall_s = std::chrono::duration<double>(clock_type::now() - rep_t0).count();
    o.energy = o.run.energy;
    o.steps = sim.steps();
    o.broken = sim.broken_beams();
    if (part) {
      // The analysis below runs on rank 0, on the whole model in the global order.
      model = part->gather();
      json decomposition = part->summary();
      if (root) result["decomposition"] = std::move(decomposition);
      if (!root) {
        outcomes.push_back(std::move(o));
        if (outcomes.back().run.status != RunStatus::completed) break;
        continue;
      }
    }
    o.state_hash = state_hash(model.particles);
    if (vtk) {
      vtk->at_end(model, sim.steps(), sim.time_s());
      result["vtk"] = vtk->to_json();
    }
    if (disk0) o.disk = disk0->measure(model);
    total_particle_steps += o.steps * o.particles;

    const analysis::FragmentLabels labels =
        analysis::label_fragments(model.particles.size(), model.beams.i.data(),
                                  model.beams.j.data(), model.beams.intact.data(),
                                  model.beams.size());
    std::vector<double> vol(labels.size.size(), 0.0);
    for (std::size_t i = 0; i < model.particles.size(); ++i) {
      const double r = model.particles.radius[i];
      vol[labels.fragment_of[i]] += 4.0 / 3.0 * M_PI * r * r * r;
    }
    if (bands) add_packing(*bands, distance0_m, model.particles, labels);
    sizes.insert(sizes.end(), labels.size.begin(), labels.size.end());
    volumes.insert(volumes.end(), vol.begin(), vol.end());
    outcomes.push_back(std::move(o));
    if (outcomes.back().run.status != RunStatus::completed) break;
  }

  if (!root) {
    // Rank 0 writes the result; the others end with the same outcome.
    const RunOutcome& last = outcomes.back().run;
    if (last.status == RunStatus::cancelled) throw RunCancelled("cancelled", json::object());
    if (last.status != RunStatus::completed) throw RunFailure(last.reason, json::object());
    return json::object();
  }
  const ReplicaOutcome& first = outcomes.front();
  result["scene"] = first.scene_summary;
  result["dt_s"] = first.dt_s;
  result["dt_crit_s"] = first.dt.dt_crit_s;
  result["stable_timestep"] = {{"omega_beams_rad_s", first.dt.omega_beams_rad_s},
                               {"omega_contact_rad_s", first.dt.omega_contact_rad_s},
                               {"bond_damping_rate_per_s", first.dt.bond_damping_rate_per_s},
                               {"lanczos_iterations", first.dt.lanczos_iterations}};
  // Energies and counts: the last replica's account; replicas are listed individually.
  result["energy"] = outcomes.back().energy.to_json();
  result["energy"]["max_balance_error"] = outcomes.back().run.max_balance_error;
  result["broken_beams"] = outcomes.back().broken;
  json reps = json::array();
  std::uint64_t steps = 0;
  std::uint64_t combined_hash = 1469598103934665603ull;
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    const auto& o = outcomes[k];
    steps += o.steps;
    combined_hash = (combined_hash ^ o.state_hash) * 1099511628211ull;
    reps.push_back({{"seed", seed + k}, {"particles", o.particles}, {"steps", o.steps},
                    {"broken_beams", o.broken}, {"wall_s", o.wall_s},
                    {"energy_balance_error", o.energy.balance_error},
                    {"status", to_string(o.run.status)}});
    if (!o.disk.is_null()) reps.back()["disk"] = o.disk;
  }
  if (!first.disk.is_null()) result["disk"] = first.disk;
  result["replicas"] = reps;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(combined_hash));
  result["state_hash"] = hex;
  const double wall_s = std::chrono::duration<double>(clock_type::now() - wall0).count();
  result["timing"] = {{"wall_s", wall_s},
                      {"steps", steps},
                      {"particle_steps_per_s", wall_s > 0 ? total_particle_steps / wall_s : 0.0}};

  json analyzed = analysis::analyze_fragments(sizes, volumes, fit_options_from(job["analysis"]));
  for (auto it = analyzed.begin(); it != analyzed.end(); ++it) result[it.key()] = it.value();
  if (bands) result["bands"] = bands->to_json();

  const RunOutcome& last = outcomes.back().run;
  if (last.status == RunStatus::cancelled) {
    result["status"] = "cancelled";
    result["error"] = "cancelled";
    throw RunCancelled("cancelled", result);
  }
  if (last.status != RunStatus::completed) {
    result["status"] = "failed";
    result["error"] = last.reason;
    throw RunFailure(last.reason, result);
  }
  return result;
}

}  // namespace brisance
