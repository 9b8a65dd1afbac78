// Measured P-wave speed of a packed bar, for calibrating the beam width against a material's
// wave speed (README, Calibration; the blast-test mortar: 3069 ± 62 m/s, Paper III Table 1).
//
// The bar (W × W × L mm, 0.1 mm particles) is built by the scene builder with the job defaults
// except packing and beam_width_factor; a sin² force pulse on its z = min face is timed, by the
// velocity-weighted centroid of each station's mean v_z, at L/3 and 2L/3 in the bar's core
// (|x|, |y| < W/4 from the axis, where the lateral release from the free sides arrives last).
// The affine estimate (lattice_p_wave_speed_m_s, which the quiet mantle uses) is printed next
// to it: it is exact for FCC's long waves only in the directional average, and an upper bound
// for a random packing, whose particles relax non-affinely.
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/api/run_job.h"
#include "engine/io/job_schema.h"
#include "engine/kernel/simulation.h"
#include "engine/loads/quiet_boundary.h"
#include "engine/scene/scene_builder.h"
#include "engine/verify/test_models.h"
#include "engine/verify/wave_bar.h"

namespace {

constexpr const char* kUsage =
    "usage: scene_wave_speed PACKING BEAM_WIDTH_FACTOR [WIDTH_MM [LENGTH_MM [THREADS]]]\n"
    "\n"
    "Measures the P-wave speed of a W × W × L bar of 0.1 mm particles (default 3 × 3 × 9 mm)\n"
    "built with PACKING (fcc | random) and scene.beam_width_factor, every other field at the\n"
    "job defaults (material included). Prints one CSV line:\n"
    "packing,beam_width_factor,particles,beams_per_particle,c_affine_m_s,c_measured_m_s,ratio\n"
    "A 3 × 3 × 9 mm random bar is ~83k particles and takes about a minute on 2 cores.\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace brisance;
  if (argc < 3 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::fputs(kUsage, argc < 3 ? stderr : stdout);
    return argc < 3 ? 2 : 0;
  }
  const std::string packing = argv[1];
  const double w = std::atof(argv[2]);
  const double W_mm = argc > 3 ? std::atof(argv[3]) : 3.0;
  const double L_mm = argc > 4 ? std::atof(argv[4]) : 9.0;
  if (argc > 5) omp_set_num_threads(std::atoi(argv[5]));
  const double d_m = 1e-4;
  nlohmann::json job;
  try {
    job = validate_job({{"scene",
                         {{"kind", "box"},
                          {"size_mm", {W_mm, W_mm, L_mm}},
                          {"particle_diameter_mm", d_m * 1e3},
                          {"packing", packing},
                          {"beam_width_factor", w}}}});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scene_wave_speed: %s\n", e.what());
    return 2;
  }
  SceneSummary summary;
  Model m = build_scene(job["scene"], material_from_job(job["material"]), 1, &summary);
  ParticleStore& p = m.particles;
  const double c_affine = lattice_p_wave_speed_m_s(m);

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
  Simulation sim(m, {.dt_s = 0.5 * verify::beam_dt_crit_s(m), .fracture = false, .contacts = false});
  sim.add_load(verify::sin2_pulse_z(face, 1e-4, pulse_s));
  sim.start();
  verify::PulseArrival::Station station[2];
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
    if (station[k].particles.empty()) {
      std::fprintf(stderr, "scene_wave_speed: a station is empty; make the bar wider\n");
      return 2;
    }
  }
  verify::PulseArrival arrival(std::move(station[0]), std::move(station[1]));
  while (sim.time_s() < arrival.last_window_end_s()) {
    sim.step();
    arrival.sample(sim.time_s(), p);
  }
  const double c = arrival.speed_m_s();
  std::printf("packing,beam_width_factor,particles,beams_per_particle,c_affine_m_s,c_measured_m_s,"
              "ratio\n%s,%g,%zu,%.3f,%.0f,%.0f,%.3f\n",
              packing.c_str(), w, p.size(), summary.beams_per_particle, c_affine, c, c / c_affine);
  return 0;
}
