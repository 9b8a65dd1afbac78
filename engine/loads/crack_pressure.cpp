#include "engine/loads/crack_pressure.h"

#include <cmath>
#include <sstream>

#include "engine/common/error.h"
#include "engine/loads/load_checks.h"

namespace brisance {

using load_checks::num;
using load_checks::require;

CrackPressure::CrackPressure(const CrackPressureSettings& s, CrackCubeFaces faces,
                             const BeamStore* body)
    : s_(s) {
  require(std::isfinite(s.P_app_Pa) && s.P_app_Pa >= 0, "P_app_Pa", s.P_app_Pa, ">= 0");
  require(std::isfinite(s.duration_s) && s.duration_s > 0, "duration_s", s.duration_s, "> 0");
  require(std::isfinite(s.p0) && std::abs(s.p0) <= 1, "p0", s.p0, "-1..1 (seed: -0.2..0.15)");
  require(!faces.flank_a.particles.empty() && !faces.flank_b.particles.empty(), "crack", 0,
          "two non-empty crack flanks (is the crack cut?)");
  std::vector<PressurePatch> patches;
  patches.push_back({std::move(faces.flank_a), s.P_app_Pa, 0.0, s.duration_s});
  patches.push_back({std::move(faces.flank_b), s.P_app_Pa, 0.0, s.duration_s});
  if (s.p0 != 0) {
    require(!faces.top.particles.empty() && !faces.bottom.particles.empty(), "p0", s.p0,
            "0 unless top and bottom face particles are given");
    // Tension-positive P_conf as a compression-positive pressure.
    patches.push_back({std::move(faces.top), -s.p0 * s.P_app_Pa});
    patches.push_back({std::move(faces.bottom), -s.p0 * s.P_app_Pa});
  }
  if (s.returning_compressive) {
    require(!faces.front.particles.empty(), "returning_compressive", 1,
            "only with front-face particles");
    require(s.fc_start_s >= 0 && s.fc_duration_s > 0 && s.fc_fraction >= 0, "fc_duration_s",
            s.fc_duration_s, "> 0 (start >= 0, fraction >= 0)");
    patches.push_back({std::move(faces.front), s.fc_fraction * s.P_app_Pa, s.fc_start_s,
                       s.fc_start_s + s.fc_duration_s});
  }
  if (s.returning_tensile) {
    require(!faces.rear.particles.empty(), "returning_tensile", 1, "only with rear-face particles");
    require(s.rc_start_s >= 0 && s.rc_duration_s > 0 && s.rc_fraction >= 0, "rc_duration_s",
            s.rc_duration_s, "> 0 (start >= 0, fraction >= 0)");
    patches.push_back({std::move(faces.rear), s.rc_fraction * s.P_app_Pa, s.rc_start_s,
                       s.rc_start_s + s.rc_duration_s});
  }
  surfaces_ = std::make_unique<SurfacePressure>(std::move(patches), body);
}

}  // namespace brisance
