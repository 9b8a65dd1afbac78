#include "engine/api/run_job.h"

#include <unistd.h>

#include <sstream>

#include "engine/api/job_runner.h"
#include "engine/api/rank_split.h"
#include "engine/api/run_files.h"
#include "engine/api/work_estimate.h"
#include "engine/io/job_schema.h"
#include "engine/api/scene_source.h"

namespace brisance {

namespace {

using json = nlohmann::json;

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * page : 0.0;
}

void check_memory(const json& job) {
  const SceneEstimate e = estimate_job_scene(job);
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
  return run_validated_job(job, control);
}

CheckpointContents read_run_checkpoint(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / run_files::kCheckpoint;
  CheckpointContents c = read_checkpoint(path);
  if (!c.run.is_object() || !c.run.contains("job") || !c.run.contains("job_hash"))
    throw InputError(path.string(), "the checkpoint holds no job");
  return c;
}

json resume_job(const std::filesystem::path& dir, RunControl control) {
  return resume_job(read_run_checkpoint(dir), dir, std::move(control));
}

json resume_job(CheckpointContents checkpoint, const std::filesystem::path& dir, RunControl control) {
  // The job as the run validated it; validated again so that a schema that no longer accepts
  // it says so here, not halfway through.
  const json job = validate_job(checkpoint.run["job"]);
  check_memory(job);
  // Over ranks rank 0 alone writes the run's files.
  if (!control.ranks || control.ranks->rank() == 0) control.output_dir = dir.string();
  return run_validated_job(job, control, std::move(checkpoint));
}

}  // namespace brisance
