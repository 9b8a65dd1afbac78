#pragma once
// Quiet (absorbing) boundary: viscous dashpots of Lysmer–Kuhlemeyer type on the boundary
// particles, F = −η_n (v·n) n − η_t (v − (v·n) n), with η_n = ρ c_p A and η_t = ρ c_s A, where
// ρ is the bulk density of the particle assembly (solid density × packing fraction), c_p, c_s
// the lattice's wave speeds and A the particle's tributary share of the boundary area. For a
// wave hitting the boundary at normal incidence this is the impedance of the missing
// half-space, so the wave leaves instead of reflecting (exact for long waves; measured
// reflection in tests/loads/test_quiet_boundary.cpp: 2 % of the incident velocity amplitude for
// the last FCC layer, 5 % for a one-diameter layer, against 101 % at a free end).
//
// Why dashpots and not the graded velocity damping of HiDEM: a dashpot matched to ρc needs one
// layer and no tuning, whereas a damping layer reflects unless its grading is gentle over a
// thickness comparable with the wavelength (tuned per pulse).
// The dashpots are spread over the boundary layer (particles whose sphere comes within
// `thickness` of the surface, default one largest diameter, or those tagged tag::quiet), each
// with an equal share of the area, so the layer's total η is ρ c × boundary area. A layer
// thinner than the wavelength acts as one boundary dashpot.
// The velocity is the leapfrog's half-step velocity at the time of apply (explicit); stable
// while η dt / m < 2, which holds for matched dashpots at dt ≤ dt_crit (η dt/m ≈ 2 c dt / a).
// work_J() is negative: the energy the boundary has absorbed.
#include <cstdint>
#include <limits>
#include <vector>

#include "engine/kernel/load.h"
#include "engine/loads/surface_pressure.h"
#include "engine/loads/work_meter.h"
#include "engine/model/model.h"

namespace brisance {

struct QuietImpedance {
  double bulk_density_kg_m3 = 2400 * 0.74;        ///< assembly mass / volume
  double p_wave_speed_m_s = 0;                    ///< required (> 0): see lattice_p_wave_speed_m_s
  double shear_to_p_ratio = 0.70710678118654752;  ///< c_s / c_p; 1/√2 for a lattice with ν ≈ 0
};

struct QuietMantleSettings {
  double axis_x_m = 0, axis_y_m = 0;
  double outer_radius_m = 0.07;
  double thickness_m = 0;      ///< 0: one largest particle diameter
  bool use_quiet_tag = false;  ///< take the particles tagged tag::quiet instead of the radius test
  /// Loaded length for the mantle area; NaN: the particles' z extent.
  double length_m = std::numeric_limits<double>::quiet_NaN();
  QuietImpedance impedance;
};

class QuietBoundary : public Load {
 public:
  /// Dashpots on a cylinder mantle; the normal is radial from the axis at the current position.
  static QuietBoundary mantle(const ParticleStore& p, const QuietMantleSettings& s);
  /// Dashpots on a planar face (normal fixed, area shared evenly).
  static QuietBoundary plane(const SurfaceFace& face, const QuietImpedance& z);

  void apply(double t_s, ParticleStore& p) override;
  double work_J() const override { return work_.work_J(); }
  ExactSum work() const override { return work_.work(); }
  void renumber(const ParticleRenumbering& r, const Model&) override { work_.keep(r.apply(particles_)); }
  void save_state(StateWriter& out) const override { work_.save_state(out); }
  void restore_state(StateReader& in) override { work_.restore_state(in); }
  const std::vector<std::uint32_t>& particles() const { return particles_; }
  double eta_normal_N_s_m() const { return eta_n_; }  ///< per particle
  double eta_tangential_N_s_m() const { return eta_t_; }

 private:
  QuietBoundary() = default;
  bool radial_ = false;
  double axis_x_m_ = 0, axis_y_m_ = 0;
  Vec3 normal_;
  double eta_n_ = 0, eta_t_ = 0;
  std::vector<std::uint32_t> particles_;
  WorkMeter work_;
};

/// Long-wave P speed of the beam lattice from affine deformation of an isotropic bond network:
/// c_p² = Σ_b L0² (k_n/5 + 2 k_t/15) / Σ m, with k_n = EA/L0 and k_t = 12EI/L0³ per intact beam
/// (for w = d, k_n = k_t and this is the FCC result Σ k L0²/3 / Σ m of the wave_speed case).
/// Random packings relax non-affinely and are somewhat slower.
double lattice_p_wave_speed_m_s(const Model& m);

/// The sum behind both lattice speeds: c_p² = Σ_b L0² · weigh(k_n, k_t) / Σ m over the intact
/// beams, `weigh` being the network's angular average (3D above, 2D in planar_constraint.h).
double affine_p_wave_speed_m_s(const Model& m, double (*weigh)(double kn, double kt));

}  // namespace brisance
