#pragma once
// Borehole pressure on the wall of a cylinder's axial hole (DESIGN §3.6, seed Papers I–III).
//
// Geometry: hole axis parallel to z through (axis_x, axis_y), hole radius R. The charge runs
// from the rear face z_rear to z_front − stemming; the detonation front starts at the rear face
// and runs towards +z at VOD, so a wall particle at height z is loaded from
// t_arrival = (z − z_rear)/VOD with p(t − t_arrival) for pulse_duration_s.
//
// Choices (documented because they set the load):
//  - wall particles are those with radial distance R − r ≤ ρ < R + wall_depth (default: one
//  diameter
//    of the largest particle), i.e. the first layer of particles around the hole, and with
//    z_rear ≤ z ≤ z_front − stemming (the stemming length carries no pressure);
//  - each wall particle carries an equal share of the charged wall area,
//    A = 2πR·(z_front − stemming − z_rear) / N_wall, so that the total radial force of the
//    fully loaded wall is exactly p × wall area; the force points radially outward from the
//    axis through the particle's current position;
//  - the post-peak pressure P_post = post_fraction · P_peak starts when the pulse at that
//    height ends (t_arrival + pulse_duration) and lasts post_duration_s. Scope all_particles
//    (Paper I: "drives all the particles outwards") pushes every particle radially with
//    P_post × its cross-section πr², timed by its height clamped to the charge; bonded_only and
//    crack_faces restrict or redirect that push (engine/loads/post_peak_push.h); scope
//    borehole_wall applies P_post as a wall pressure on the wall particles only.
//    The all_particles push gives each particle the acceleration 3·P_post/(4ρr), ∝ 1/diameter:
//    post_fraction is tied to the resolution it was calibrated at (the lab cylinder at 3 mm and
//    85 MPa, default material: 0.004 / 0.01 / 0.015 / 0.02 → largest fragment 0.96 / 0.88 /
//    0.72 / 0.51; the example uses 0.02, Paper II's "P_post ~ 0.02 P_peak").
// Work is integrated per loaded particle with the trapezoidal rule (WorkMeter). Each step costs
// O(loaded particles) and nothing once every window has closed.
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "engine/kernel/load.h"
#include "engine/loads/post_peak_push.h"
#include "engine/loads/work_meter.h"

namespace brisance {

struct BoreholeSettings {
  double axis_x_m = 0, axis_y_m = 0;
  double hole_radius_m = 5e-3;
  double wall_depth_m = 0;  ///< 0: the largest particle diameter
  /// Faces of the cylinder; NaN: the particles' extent (min z − r, max z + r).
  double z_rear_m = std::numeric_limits<double>::quiet_NaN();
  double z_front_m = std::numeric_limits<double>::quiet_NaN();
  double stemming_m = 0.02;
  double vod_m_s = 7300;
  double pulse_duration_s = 1e-6;  ///< how long p(t_local) acts at each height (Paper I: 1 µs)
  double post_fraction = 0;        ///< P_post / P_peak (seed: 0.0025–0.06); 0 = none
  double post_duration_s = 30e-6;
  PostPeakScope post_scope = PostPeakScope::all_particles;
};

class BoreholePressure : public Load {
 public:
  // apply() expects non-decreasing times (as a run calls it): a window once closed stays
  // closed and costs nothing.
  using PressureFn = std::function<double(double t_local_s)>;
  /// `pressure_Pa` is the history p(t_local) (TrivinoMohanty, RectangularPulse or any callable);
  /// `P_peak_Pa` scales the post-peak pressure. Particle lists are fixed here: the particles
  /// must not be renumbered afterwards. `beams` and `strain_threshold` (ε_crit) serve the
  /// post_scope bonded_only and crack_faces (borrowed; see PostPeakPush). Throws InputError for
  /// bad settings or an empty wall.
  BoreholePressure(const ParticleStore& p, const BoreholeSettings& s, PressureFn pressure_Pa,
                   double P_peak_Pa, const BeamStore* beams = nullptr,
                   double strain_threshold = 3e-4);
  void apply(double t_s, ParticleStore& p) override;
  double work_J() const override { return work().value(); }
  ExactSum work() const override {
    ExactSum w = wall_work_.work();
    if (post_) w += post_->work();
    return w;
  }
  /// Over ranks: scopes all_particles and borehole_wall only (the others need the whole
  /// lattice's bonds; they throw RunError).
  void renumber(const ParticleRenumbering& r, const Model& m) override;
  void save_state(StateWriter& out) const override;
  void restore_state(StateReader& in) override;
  /// Work of the post-peak push alone (0 for scope borehole_wall, booked with the wall), J.
  double post_work_J() const { return post_ ? post_->work().value() : 0.0; }
  /// Particles the post-peak push acted on at the last step.
  std::size_t post_pushed() const { return post_ ? post_->pushed() : 0; }

  const std::vector<std::uint32_t>& wall_particles() const { return wall_; }
  double wall_area_m2() const { return wall_area_m2_; }
  double tributary_area_m2() const { return tributary_m2_; }
  double z_rear_m() const { return s_.z_rear_m; }
  double z_charge_end_m() const { return z_charge_end_m_; }
  /// Front arrival time at height z (clamped to the charged length).
  double arrival_time_s(double z_m) const;

 private:
  Vec3 radial_unit(const ParticleStore& p, std::uint32_t i) const;

  BoreholeSettings s_;
  PressureFn pressure_;
  double P_post_Pa_ = 0;
  double z_charge_end_m_ = 0, wall_area_m2_ = 0, tributary_m2_ = 0;
  std::vector<std::uint32_t> wall_;
  std::vector<double> wall_arrival_s_;
  std::optional<PostPeakPush> post_;  // every scope but borehole_wall
  double wall_end_s_ = 0;
  bool wall_closed_ = false;
  WorkMeter wall_work_;
};

}  // namespace brisance
