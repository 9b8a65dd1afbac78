#pragma once
// Uniform pressures on sets of surface particles during time windows: the building block of the
// crack-flank, confinement and returning-wave loads. Each patch spreads its total area evenly
// over its particles (equal tributary area), so the patch's total force is exactly
// −pressure × area × outward normal; pressure > 0 is compression (pushes into the material).
#include <cstdint>
#include <limits>
#include <vector>

#include "engine/kernel/load.h"
#include "engine/loads/work_meter.h"
#include "engine/model/beam_store.h"

namespace brisance {

/// A set of particles forming one planar surface.
struct SurfaceFace {
  std::vector<std::uint32_t> particles;
  Vec3 outward_normal{0, 0, 1};  ///< unit, out of the material (into a crack gap for a flank)
  double area_m2 = 0;            ///< the face's area, shared evenly by its particles
};

struct PressurePatch {
  SurfaceFace face;
  double pressure_Pa = 0;  ///< > 0 compression
  double t_on_s = 0;
  double t_off_s = std::numeric_limits<double>::infinity();  ///< acts for t_on <= t < t_off
};

class SurfacePressure : public Load {
 public:
  // apply() expects non-decreasing times (as a run calls it): a window once closed stays
  // closed and costs nothing.
  /// Throws InputError for a patch with particles but no area, or a non-unit normal.
  /// With `body` (the model's beams, which must outlive the load), the pressure acts on the
  /// body only: a face particle that has lost all its beams is a chip that broke free, and
  /// pushing it on would fling it off (tens of m/s in a few µs under confinement); it drops its
  /// share, so the face's total force falls by area/n per detached particle.
  explicit SurfacePressure(std::vector<PressurePatch> patches, const BeamStore* body = nullptr);
  void apply(double t_s, ParticleStore& p) override;
  double work_J() const override { return work_.work_J(); }
  ExactSum work() const override { return work_.work(); }
  /// Each patch keeps its area and its particle count n (a face particle's share stays area/n).
  void renumber(const ParticleRenumbering& r, const Model& m) override;
  void save_state(StateWriter& out) const override;
  void restore_state(StateReader& in) override;
  const std::vector<PressurePatch>& patches() const { return patches_; }
  /// Face particles (counted once per patch) released because they lost all their beams.
  std::size_t detached_count() const;

 private:
  /// Marks face particles that hold no intact beam. A particle loses beams only through the
  /// kernel, which tags it lost_beam; the sweep over the beams runs only while such a particle
  /// is still loaded, and at most every kRecheckCalls calls (a released chip gets at most that
  /// many extra pushes).
  void release_detached(const ParticleStore& p);
  static constexpr int kRecheckCalls = 16;
  const BeamStore* body_ = nullptr;
  std::vector<std::vector<unsigned char>> detached_;  ///< per patch, per face particle
  std::vector<unsigned char> has_intact_;             ///< scratch, per particle
  int calls_since_check_ = 0;
  std::vector<PressurePatch> patches_;
  std::vector<std::size_t> first_slot_;
  std::vector<std::size_t> share_count_;  ///< per patch: the face's particle count as built
  std::vector<unsigned char> closed_;
  WorkMeter work_;
};

/// Particles whose sphere comes within `depth_m` of the face of their bounding box on `axis`
/// (0 = x, 1 = y, 2 = z) at the high (`high` = true) or low end; outward normal ±e_axis and the
/// area of the box face from the particles' extent.
SurfaceFace box_face(const ParticleStore& p, int axis, bool high, double depth_m);

}  // namespace brisance
