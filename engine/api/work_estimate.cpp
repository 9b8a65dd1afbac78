#include "engine/api/work_estimate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <omp.h>
#include <string>

#include <tbb/task_arena.h>

#include "engine/api/run_job.h"
#include "engine/kernel/contacts.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/model/beam_store.h"
#include "engine/model/particle_store.h"

namespace brisance {

namespace {

using nlohmann::json;

/// Patch edge in largest particle diameters: a few hundred particles, built in milliseconds,
/// with interior particles whose full neighbourhood the Lanczos bound sees.
constexpr double kPatchDiameters = 7;

/// The job's scene cut down to a patch of the same lattice: a cube for the 3-D shapes, a small
/// disk (the in-plane layer) for disks; never larger than the scene itself.
json patch_scene(const json& scene) {
  json p = scene;
  const double d = std::max(scene["particle_diameter_mm"].get<double>(),
                            scene["particle_diameter_2_mm"].get<double>());
  const double edge = kPatchDiameters * d;
  const std::string kind = scene["kind"].get<std::string>();
  if (kind == "disk") {
    p["diameter_mm"] = std::min(scene["diameter_mm"].get<double>(), 2 * edge);
    p["hole_diameter_mm"] = 0.0;
    p["quiet_mantle"] = false;
    return p;
  }
  double size[3] = {edge, edge, edge};
  if (kind == "box" || kind == "crack_cube") {
    const json& s = scene["size_mm"];
    for (int k = 0; k < 3; ++k)
      size[k] = std::min(edge, s.is_array() ? s[k].get<double>() : s.get<double>());
  } else {  // cylinder: the cube inside it
    const double inner = std::min(scene["diameter_mm"].get<double>() / std::sqrt(2.0),
                                  scene["length_mm"].get<double>());
    for (double& x : size) x = std::min(edge, inner);
  }
  p["kind"] = "box";
  p["size_mm"] = {size[0], size[1], size[2]};
  p["quiet_mantle"] = false;
  return p;
}

/// One OpenMP thread for the calling thread while it lives: a patch is too small to share, and
/// a service's request threads should not each start a team of their own.
class SerialOpenMP {
 public:
  SerialOpenMP() : before_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SerialOpenMP() { omp_set_num_threads(before_); }
  SerialOpenMP(const SerialOpenMP&) = delete;
  SerialOpenMP& operator=(const SerialOpenMP&) = delete;

 private:
  int before_;
};

/// dt_crit of the patch; repeated submissions of one lattice and material reuse it. One patch
/// is built at a time, so a burst of identical submissions builds it once.
double patch_dt_crit_s(const json& job) {
  const json patch = patch_scene(job["scene"]);
  const std::string key = patch.dump() + job["material"].dump() + job["seed"].dump();
  static std::mutex mutex;
  static std::map<std::string, double> cache;
  std::lock_guard lock(mutex);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  SerialOpenMP serial;
  const Material material = material_from_job(job["material"]);
  SceneSummary summary;
  // The builder's oneTBB work on one thread too.
  tbb::task_arena one_thread(1);
  Model model = one_thread.execute(
      [&] { return build_scene(patch, material, job["seed"].get<std::uint64_t>(), &summary); });
  Adjacency adj;
  adj.build(model.particles.size(), model.beams);
  const ContactParameters cp = ContactParameters::from(material, summary.d_min_m);
  const double dt = stable_timestep(model, adj, cp.stiffness_N_m, cp.damping_ratio).dt_crit_s;
  if (cache.size() > 256) cache.clear();
  cache[key] = dt;
  return dt;
}

}  // namespace

double estimate_run_bytes(const SceneEstimate& e) {
  // Contacts: ~170 B per candidate particle (pair entries with their joining beam, cell-ordered
  // coordinate copies), 48 B of dissipative load sums, 9 B of pair energy and touching flag, and
  // 8 B per grid cell, counted as if every particle were a candidate. The builder's temporaries
  // are about one more particle set.
  constexpr double kContactBytesPerParticle = 170 + 48 + 9 + 8;
  const double per_particle = 2.0 * ParticleStore::bytes_per_particle() +
                              Adjacency::bytes_per_particle() + kContactBytesPerParticle;
  const double per_beam = BeamStore::bytes_per_beam() + Adjacency::max_bytes_per_beam();
  return per_particle * e.particles + per_beam * e.beams;
}

WorkEstimate estimate_work(const json& job) {
  WorkEstimate w;
  const SceneEstimate e = estimate_scene(job["scene"]);
  w.particles = e.particles;
  w.beams = e.beams;
  w.memory_bytes = estimate_run_bytes(e);
  w.replicas = job["replicas"].get<int>();
  w.dt_s = job["run"]["dt_safety"].get<double>() * patch_dt_crit_s(job);
  // As the run loop counts them: t_end reached within half a step.
  w.steps = std::max(1.0, std::round(job["run"]["t_end_us"].get<double>() * 1e-6 / w.dt_s));
  w.particle_steps = static_cast<double>(w.particles) * w.steps * w.replicas;
  return w;
}

}  // namespace brisance
