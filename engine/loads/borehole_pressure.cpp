#include "engine/loads/borehole_pressure.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/common/error.h"
#include "engine/loads/load_checks.h"

namespace brisance {

using load_checks::num;
using load_checks::require;

BoreholePressure::BoreholePressure(const ParticleStore& p, const BoreholeSettings& s,
                                   PressureFn pressure_Pa, double P_peak_Pa,
                                   const BeamStore* beams, double strain_threshold)
    : s_(s), pressure_(std::move(pressure_Pa)) {
  require(s.hole_radius_m > 0 && std::isfinite(s.hole_radius_m), "hole_radius_m", s.hole_radius_m,
          "> 0");
  require(s.wall_depth_m >= 0, "wall_depth_m", s.wall_depth_m, ">= 0 (0: one particle diameter)");
  require(s.stemming_m >= 0, "stemming_m", s.stemming_m, ">= 0");
  require(s.vod_m_s > 0 && std::isfinite(s.vod_m_s), "vod_m_s", s.vod_m_s, "> 0");
  require(s.pulse_duration_s > 0 && std::isfinite(s.pulse_duration_s), "pulse_duration_s",
          s.pulse_duration_s, "> 0, finite");
  require(s.post_fraction >= 0 && s.post_fraction <= 1, "post_fraction", s.post_fraction, "0..1");
  require(s.post_duration_s >= 0 && std::isfinite(s.post_duration_s), "post_duration_s",
          s.post_duration_s, ">= 0");
  require(static_cast<bool>(pressure_), "pressure_history", 0, "a pressure function");
  P_post_Pa_ = s.post_fraction * P_peak_Pa;

  double zlo = 1e300, zhi = -1e300, rmax = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    zlo = std::min(zlo, p.pz[i] - p.radius[i]);
    zhi = std::max(zhi, p.pz[i] + p.radius[i]);
    rmax = std::max(rmax, p.radius[i]);
  }
  if (std::isnan(s_.z_rear_m)) s_.z_rear_m = zlo;
  if (std::isnan(s_.z_front_m)) s_.z_front_m = zhi;
  z_charge_end_m_ = s_.z_front_m - s_.stemming_m;
  require(z_charge_end_m_ > s_.z_rear_m, "stemming_m", s.stemming_m,
          "< charge column length z_front − z_rear = " + num(s_.z_front_m - s_.z_rear_m) + " m");
  const double depth = s.wall_depth_m > 0 ? s.wall_depth_m : 2 * rmax;

  for (std::uint32_t i = 0; i < p.size(); ++i) {
    const double rho = std::hypot(p.px[i] - s.axis_x_m, p.py[i] - s.axis_y_m);
    // rho >= R − r: a centre inside the hole means the hole radius does not match the scene.
    if (rho >= s.hole_radius_m - p.radius[i] && rho < s.hole_radius_m + depth &&
        p.pz[i] >= s_.z_rear_m && p.pz[i] <= z_charge_end_m_) {
      wall_.push_back(i);
      wall_arrival_s_.push_back(arrival_time_s(p.pz[i]));
    }
  }
  if (wall_.empty())
    throw InputError("/load/hole_radius_m",
                     "borehole pressure: no particle lies within " + num(depth) +
                         " m of the hole wall (R = " + num(s.hole_radius_m) +
                         " m) along the charge; check the hole and the particle size");
  wall_area_m2_ = 2 * M_PI * s.hole_radius_m * (z_charge_end_m_ - s_.z_rear_m);
  tributary_m2_ = wall_area_m2_ / wall_.size();
  const double wall_window =
      s.pulse_duration_s +
      (s.post_scope == PostPeakScope::borehole_wall && P_post_Pa_ > 0 ? s.post_duration_s : 0.0);
  wall_end_s_ = *std::max_element(wall_arrival_s_.begin(), wall_arrival_s_.end()) + wall_window;
  wall_work_.resize(wall_.size());

  if (s.post_scope != PostPeakScope::borehole_wall && P_post_Pa_ > 0 && s.post_duration_s > 0) {
    std::vector<std::uint32_t> pushed;
    std::vector<double> start;
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      const double rho = std::hypot(p.px[i] - s.axis_x_m, p.py[i] - s.axis_y_m);
      if (rho < 1e-9 * s.hole_radius_m) continue;  // on the axis: no radial direction
      pushed.push_back(i);
      start.push_back(arrival_time_s(p.pz[i]) + s.pulse_duration_s);
    }
    post_.emplace(p, s.post_scope, P_post_Pa_, std::move(pushed), std::move(start),
                  s.post_duration_s, beams, strain_threshold,
                  PostPeakRegion{s.axis_x_m, s.axis_y_m, s.hole_radius_m, depth});
  }
}

void BoreholePressure::renumber(const ParticleRenumbering& r, const Model& m) {
  // The tributary area, the window ends and the charge geometry came from the whole wall.
  const std::vector<std::size_t> wall_kept = r.apply(wall_);
  keep_entries(wall_arrival_s_, wall_kept);
  wall_work_.keep(wall_kept);
  if (post_) post_->renumber(r, m);
}

double BoreholePressure::arrival_time_s(double z_m) const {
  return (std::clamp(z_m, s_.z_rear_m, z_charge_end_m_) - s_.z_rear_m) / s_.vod_m_s;
}

Vec3 BoreholePressure::radial_unit(const ParticleStore& p, std::uint32_t i) const {
  const double dx = p.px[i] - s_.axis_x_m, dy = p.py[i] - s_.axis_y_m;
  const double rho = std::hypot(dx, dy);
  return rho > 0 ? Vec3{dx / rho, dy / rho, 0} : Vec3{};
}

void BoreholePressure::apply(double t_s, ParticleStore& p) {
  // After a window closes, one more record of zero force completes the trapezoid; then skip.
  if (!wall_closed_) {
    const bool post_on_wall = s_.post_scope == PostPeakScope::borehole_wall && P_post_Pa_ > 0;
    for (std::size_t k = 0; k < wall_.size(); ++k) {
      const std::uint32_t i = wall_[k];
      const double t_local = t_s - wall_arrival_s_[k];
      double pr = 0;
      if (t_local >= 0 && t_local < s_.pulse_duration_s)
        pr = pressure_(t_local);
      else if (post_on_wall && t_local >= s_.pulse_duration_s &&
               t_local < s_.pulse_duration_s + s_.post_duration_s)
        pr = P_post_Pa_;
      const Vec3 f = (pr * tributary_m2_) * radial_unit(p, i);
      wall_work_.record(k, f, p.position(i));
      p.fx[i] += f.x;
      p.fy[i] += f.y;
      p.fz[i] += f.z;
    }
    if (t_s > wall_end_s_) wall_closed_ = true;
  }
  if (post_) post_->apply(t_s, p);
}


void BoreholePressure::save_state(StateWriter& out) const {
  // Layout: wall closed, post closed, wall work, post work (an empty meter without a push).
  out.put(wall_closed_);
  out.put(post_ ? post_->closed() : true);
  wall_work_.save_state(out);
  if (post_)
    post_->save_work(out);
  else
    WorkMeter().save_state(out);
}

void BoreholePressure::restore_state(StateReader& in) {
  in.get(wall_closed_);
  bool post_closed = true;
  in.get(post_closed);
  wall_work_.restore_state(in);
  if (post_) {
    post_->restore_work(in, post_closed);
  } else {
    WorkMeter none;
    none.restore_state(in);
  }
}

}  // namespace brisance
