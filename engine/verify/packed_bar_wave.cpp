#include "engine/verify/packed_bar_wave.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "engine/api/run_job.h"
#include "engine/io/job_schema.h"
#include "engine/kernel/simulation.h"
#include "engine/loads/quiet_boundary.h"
#include "engine/scene/scene_builder.h"
#include "engine/verify/test_models.h"
#include "engine/verify/wave_bar.h"

namespace brisance::verify {

PackedBarWave measure_packed_bar_wave(const std::string& packing, double beam_width_factor,
                                      double W_mm, double L_mm, double d_mm,
                                      const nlohmann::json& material) {
  nlohmann::json raw = {{"scene",
                         {{"kind", "box"},
                          {"size_mm", {W_mm, W_mm, L_mm}},
                          {"particle_diameter_mm", d_mm},
                          {"packing", packing},
                          {"beam_width_factor", beam_width_factor}}}};
  if (!material.empty()) raw["material"] = material;
  const nlohmann::json job = validate_job(raw);
  SceneSummary summary;
  Model m = build_scene(job["scene"], material_from_job(job["material"]), 1, &summary);
  ParticleStore& p = m.particles;
  PackedBarWave out{.particles = p.size(),
                    .beams_per_particle = summary.beams_per_particle,
                    .c_affine_m_s = lattice_p_wave_speed_m_s(m)};
  const double c_affine = out.c_affine_m_s, d_m = d_mm * 1e-3;

  double zmin = 1e300, cx = 0, cy = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    zmin = std::min(zmin, p.pz[i]);
    cx += p.px[i];
    cy += p.py[i];
  }
  cx /= p.size();
  cy /= p.size();
  const double W = W_mm * 1e-3, L = L_mm * 1e-3;
  // Ten diameters long: short against the bar's width (uniaxial strain in the core), long
  // against the particles (the centroid barely disperses).
  const double pulse_s = 10 * d_m / c_affine;
  std::vector<std::uint32_t> face;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    if (p.pz[i] < zmin + 0.6 * d_m) face.push_back(i);
  Simulation sim(m, {.dt_s = 0.5 * beam_dt_crit_s(m), .fracture = false, .contacts = false});
  sim.add_load(sin2_pulse_z(face, 1e-4, pulse_s));
  sim.start();
  PulseArrival::Station station[2];
  for (int k = 0; k < 2; ++k) {
    station[k].z_m = zmin + (k + 1) * L / 3;
    // Open until a pulse at 0.6 × the affine speed has passed, and closed before the far-end
    // reflection (at the affine speed, an upper bound) comes back.
    const double z = station[k].z_m - zmin;
    station[k].window_end_s = std::min(z / (0.6 * c_affine) + pulse_s, (2 * L - z) / c_affine);
    for (std::uint32_t i = 0; i < p.size(); ++i)
      if (std::abs(p.pz[i] - station[k].z_m) < 0.5 * d_m && std::abs(p.px[i] - cx) < W / 4 &&
          std::abs(p.py[i] - cy) < W / 4)
        station[k].particles.push_back(i);
    if (station[k].particles.empty())
      throw std::invalid_argument("packed bar wave: a station is empty; make the bar wider");
  }
  PulseArrival arrival(std::move(station[0]), std::move(station[1]));
  while (sim.time_s() < arrival.last_window_end_s()) {
    sim.step();
    arrival.sample(sim.time_s(), p);
  }
  out.c_measured_m_s = arrival.speed_m_s();
  return out;
}

}  // namespace brisance::verify
