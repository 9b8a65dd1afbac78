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

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "engine/verify/packed_bar_wave.h"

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
  verify::PackedBarWave bar;
  try {
    bar = verify::measure_packed_bar_wave(packing, w, W_mm, L_mm);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scene_wave_speed: %s\n", e.what());
    return 2;
  }
  std::printf("packing,beam_width_factor,particles,beams_per_particle,c_affine_m_s,c_measured_m_s,"
              "ratio\n%s,%g,%zu,%.3f,%.0f,%.0f,%.3f\n",
              packing.c_str(), w, bar.particles, bar.beams_per_particle, bar.c_affine_m_s,
              bar.c_measured_m_s, bar.c_measured_m_s / bar.c_affine_m_s);
  return 0;
}
