#pragma once
// The pressurized edge crack of the crack cube (seed Paper IV Fig. 4a, thesis §3.5, DESIGN §3.6).
//
//  - P_app on both crack flanks for t < duration: each flank is pushed away from the crack
//    plane (force −P_app · A · n_out, n_out pointing out of the material into the gap), so the
//    two flanks get opposite forces;
//  - confinement P_conf = p0 · P_app on the top and bottom faces for the whole run, tension
//    positive as in Paper IV: p0 < 0 is compression (inward force), p0 > 0 pulls outward;
//  - optional returning compressive wave (thesis §3.5, P_fc): a compressive pressure
//    fc_fraction · P_app on the front face from 4 µs. The thesis gives its start and
//    amplitude, not its duration; the default 4 µs makes it last until P_app ends at 8 µs;
//  - optional returning tensile wave (P_rc): a compressive pulse rc_fraction · P_app on the rear
//    face for 0.5 µs from 4 µs; it travels to the opposite free face and returns as tension.
//    The thesis chose its amplitude "to avoid spalling" without giving it; default P_app.
// "Front" and "rear" are whatever faces the caller passes (see the scene); areas are shared
// evenly by each face's particles (SurfacePressure), so every face's force sums to
// pressure × area.
#include <memory>

#include "engine/loads/surface_pressure.h"

namespace brisance {

struct CrackPressureSettings {
  double P_app_Pa = 5e6;
  double duration_s = 8e-6;
  double p0 = 0;  ///< P_conf / P_app, tension positive (Paper IV: −0.2 … +0.15)
  bool returning_compressive = false;
  double fc_start_s = 4e-6, fc_duration_s = 4e-6, fc_fraction = 1.0;
  bool returning_tensile = false;
  double rc_start_s = 4e-6, rc_duration_s = 0.5e-6, rc_fraction = 1.0;
};

struct CrackCubeFaces {
  SurfaceFace flank_a, flank_b;  ///< the two crack flanks; area = crack area (depth × width)
  SurfaceFace top, bottom;       ///< confinement faces (normal to the crack plane)
  SurfaceFace front, rear;       ///< returning-wave faces; may stay empty when not used
};

class CrackPressure : public Load {
 public:
  /// Throws InputError for bad settings, empty flanks, or a requested wave on an empty face.
  /// `body`: see SurfacePressure (face particles that lose all their beams stop being pushed).
  CrackPressure(const CrackPressureSettings& s, CrackCubeFaces faces,
                const BeamStore* body = nullptr);
  void apply(double t_s, ParticleStore& p) override { surfaces_->apply(t_s, p); }
  double work_J() const override { return surfaces_->work_J(); }
  ExactSum work() const override { return surfaces_->work(); }
  void renumber(const ParticleRenumbering& r, const Model& m) override { surfaces_->renumber(r, m); }
  void save_state(StateWriter& out) const override { surfaces_->save_state(out); }
  void restore_state(StateReader& in) override { surfaces_->restore_state(in); }
  const SurfacePressure& surfaces() const { return *surfaces_; }
  double P_conf_Pa() const { return s_.p0 * s_.P_app_Pa; }

 private:
  CrackPressureSettings s_;
  std::unique_ptr<SurfacePressure> surfaces_;
};

}  // namespace brisance
