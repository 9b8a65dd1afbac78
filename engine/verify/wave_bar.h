#pragma once
// The wave_speed verification problem, reusable: the case (verify_dynamics.cpp) runs it at
// dt_safety 0.5, the time-step sweep (bench/speed_accuracy/sa_driver.cpp) runs it at many and
// adds its energy-balance checks through the after-step hook. The pulse and its timing are
// also used on other bars (bench/drivers/scene_wave_speed.cpp).
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "engine/kernel/simulation.h"
#include "engine/model/model.h"

namespace brisance::verify {

/// A 4×4×120-cell FCC bar, d = 0.1 mm, w = d (each beam an isotropic spring, Poisson ratio 0, so
/// uniaxial strain is exact even with free faces), of the reference material.
struct WaveBar {
  Model model;
  double cell_m = 0;      ///< cube side a = d√2
  double zmin_m = 0;      ///< the loaded face (lowest particle centres)
  double c_ref_m_s = 0;   ///< axial_wave_speed_z_m_s of the bar
  double pulse_s = 0;     ///< duration of the sin² force pulse (≈ 30 cells long)
  double dt_crit_s = 0;   ///< beam_dt_crit_s of the bar (test_models.h)
};

WaveBar wave_bar();

/// Long-wave speed of uniaxial strain along z from the beams' axial springs alone,
/// c² = Σ_beams k_b Δz_b² / Σ m with k_b = f_b E w²/L_b and m = (4/3)πr³ρ, Δz from the rest
/// positions: exact for w = d (k_n = k_t) with Poisson ratio 0.
double axial_wave_speed_z_m_s(const Model& m);

/// The same sum for the bulk FCC lattice of w = d beams: per particle 6 beams of k = E d, 4 of them
/// with Δz² = d²/2, over m = ρπd³/6, so c = √(12E/(πρ)).
double bulk_fcc_wave_speed_m_s(double E_Pa, double density_kg_m3);

/// Force F0·sin²(πt/τ) along +z on each particle of `face` while t < τ.
std::unique_ptr<Load> sin2_pulse_z(std::vector<std::uint32_t> face, double F0_N, double tau_s);

/// The arrival of a pulse at two stations: each station's mean v_z, summed while its window is
/// open, gives a velocity-weighted centroid time; the speed is the stations' distance over the
/// difference of those times.
class PulseArrival {
 public:
  struct Station {
    std::vector<std::uint32_t> particles;  ///< non-empty
    double z_m = 0;
    double window_end_s = 0;  ///< samples after this time are ignored (before its reflection)
  };
  PulseArrival(Station near, Station far) : station_{std::move(near), std::move(far)} {}
  void sample(double t_s, const ParticleStore& p);
  double speed_m_s() const;
  double last_window_end_s() const;

 private:
  Station station_[2];
  double sum_tv_[2] = {0, 0}, sum_v_[2] = {0, 0};
};

/// Called after every step; returning false stops the run (no speed is measured then).
using WaveStepHook = std::function<bool(Simulation&)>;

struct WaveSpeedRun {
  double c_m_s = 0;               ///< measured; NaN when the hook stopped the run
  double dt_s = 0;
  std::uint64_t steps = 0;
  bool stopped = false;           ///< the hook returned false
  double wall_s = 0;              ///< sim.start() to the last step, the hook's work included
  double final_balance_error = 0; ///< energy balance after the last step; NaN when stopped
};

/// Pushes the bar's z = min face with the sin² pulse (fracture and contacts off) at
/// dt = dt_safety × dt_crit and times the pulse's arrival at 40 and 80 cells: each station's
/// mean v_z, windowed to its incoming pulse (before the far-end reflection), gives a
/// velocity-weighted centroid time; the speed is the station distance over their difference.
/// The run ends once the pulse has passed the far station. Moves the bar's particles.
WaveSpeedRun run_wave_bar(WaveBar& bar, double dt_safety, const WaveStepHook& after_step = {});

}  // namespace brisance::verify
