#pragma once
// End-face crack measures of the disk scene (Paper I, Tables 4–5 of its FEM disks), from which
// beams broke. Geometry is the initial configuration (where each beam was), so fragments that
// fly apart do not move the measures.
//
// radial_cracks_at_mantle: the outermost ring — beams whose two particles both started within
// one diameter of the outermost centres (ρ ≥ R − r − d) and whose chord is closer to tangential
// than to radial (|n·ρ̂| < 1/√2: the beams a radial crack cuts; spalling along the mantle cuts
// the radial ones) — is divided into sectors of two particle diameters of arc. A sector is
// cracked when one of its ring beams broke; each run of neighbouring cracked sectors (around
// the circle) is one crack reaching the mantle. A ring cracked in every sector cannot be
// resolved into cracks: the count is then sectors/2 (every other sector) and `saturated` true.
//
// crushed_zone_diameter_mm: the broken fraction of beams in radial bins one diameter wide,
// binned by the initial radius of the beam's midpoint, from the hole wall out; the crushed
// radius r_c is where that fraction first falls below 50 %, interpolated linearly between the
// centres of the last bin at or above 50 % and the first below; r_c = the hole radius when the
// first bin is already below 50 %. The diameter is 2 r_c (it includes the hole, as in Paper I).
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/io/vtk_writer.h"

namespace brisance {

struct DiskGeometry {
  double radius_m = 0.07;
  double hole_radius_m = 0.005;
  double particle_diameter_m = 5e-4;
};

struct DiskMeasures {
  int radial_cracks_at_mantle = 0;
  int ring_sectors = 0;
  int cracked_sectors = 0;
  bool saturated = false;
  double crushed_zone_diameter_m = 0;
  std::vector<double> bin_outer_radius_m, bin_broken_fraction;
  nlohmann::json to_json() const;
};

/// x0, y0: initial particle positions (m, disk centre at the origin); `initial`: the beams the
/// run started with; `current`: the beam store after the run.
DiskMeasures measure_disk(const std::vector<double>& x0, const std::vector<double>& y0,
                          const std::vector<BeamEnds>& initial, const BeamStore& current,
                          const DiskGeometry& g);

/// What the disk measures need from the start of a run (positions, beams), kept by run_job.
class DiskRecorder {
 public:
  DiskRecorder(const nlohmann::json& scene, const Model& model);
  nlohmann::json measure(const Model& model) const {
    return measure_disk(x0_, y0_, initial_, model.beams, geometry_).to_json();
  }

 private:
  std::vector<double> x0_, y0_;
  std::vector<BeamEnds> initial_;
  DiskGeometry geometry_;
};

}  // namespace brisance
