#pragma once
// The P-wave speed of a packed bar as the scene builder makes it (random or FCC packing, the
// job's beam width and material), for checking the lattice against a material's measured wave
// speed (the blast-test mortar: 3069 ± 62 m/s, Paper III Table 1). Shared by the calibration
// driver (bench/drivers/scene_wave_speed.cpp) and the slow target test.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace brisance::verify {

struct PackedBarWave {
  std::size_t particles = 0;
  double beams_per_particle = 0;
  double c_affine_m_s = 0;    ///< lattice_p_wave_speed_m_s: the quiet mantle's estimate
  double c_measured_m_s = 0;  ///< pulse centroid timed between two stations in the core
};

/// Builds a W × W × L mm box (`scene.kind` box, `particle_diameter_mm` d) of `packing` and
/// `beam_width_factor` with every other job field at its default (`material` may override the
/// material), and times a sin² force pulse on its z = min face at L/3 and 2L/3 in the bar's
/// core (|x|, |y| < W/4 from the axis, where the lateral release from the free sides arrives
/// last). Throws std::invalid_argument when a station is empty (bar too
/// narrow for d); a refused job throws what validate_job throws.
PackedBarWave measure_packed_bar_wave(const std::string& packing, double beam_width_factor,
                                      double W_mm, double L_mm, double d_mm = 0.1,
                                      const nlohmann::json& material = nlohmann::json::object());

}  // namespace brisance::verify
