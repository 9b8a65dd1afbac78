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
// That is the tensile-failure zone (where the beams broke).
//
// compressive_crushed_zone_diameter_mm: the crushed zone as Paper I's FEM defines it, where the
// compressive equivalent plastic strain accumulated, i.e. where the material was loaded past its
// compressive strength. Per bond, the most compressive strain (L − L0)/L0 the pair reached is
// recorded every step until the bond opens (stretched past 2 ε_crit: broken, and what presses
// the pair together afterwards is debris colliding); a bond yielded in compression when that
// strain passed −σ_c/E (σ_c the
// compressive strength, E the material's modulus). Only bonds whose chord is closer to radial
// than tangential are counted (|n·ρ̂| ≥ 1/√2: the ones the borehole pressure compresses), binned
// like the tensile measure; the zone ends where the yielded fraction first falls below 50 %.
#include <cstdint>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/io/vtk_writer.h"
#include "engine/kernel/load.h"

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
  /// Compressive (FEM-like) measure; negative when no compression history was recorded.
  double compressive_crushed_zone_diameter_m = -1;
  double compressive_strength_Pa = 0;
  std::vector<double> bin_yielded_fraction;
  nlohmann::json to_json() const;
};

/// x0, y0: initial particle positions (m, disk centre at the origin); `initial`: the beams the
/// run started with; `current`: the beam store after the run. `min_strain` (one per initial
/// beam, or empty) is each bond's most compressive strain over the run, `yield_strain` > 0 the
/// compressive strain at σ_c.
DiskMeasures measure_disk(const std::vector<double>& x0, const std::vector<double>& y0,
                          const std::vector<BeamEnds>& initial, const BeamStore& current,
                          const DiskGeometry& g, const std::vector<double>& min_strain = {},
                          double yield_strain = 0);

/// Records each initial bond's most compressive strain every step. A Load that adds no force
/// (work 0), so it sees every step's positions; owned by the Simulation, read after the run.
/// Its record is part of a checkpoint. It reads the whole lattice, so it is not split over ranks
/// (Load::renumber throws): a run over ranks leaves the compressive measure out.
class BondCompressionRecorder : public Load {
 public:
  explicit BondCompressionRecorder(const Model& model);
  void apply(double t_s, ParticleStore& p) override;
  double work_J() const override { return 0; }
  void save_state(StateWriter& out) const override {
    out.put(min_strain_);
    out.put(opened_);
  }
  void restore_state(StateReader& in) override {
    in.get(min_strain_);
    in.get(opened_);
  }
  const std::vector<double>& min_strain() const { return min_strain_; }

 private:
  std::vector<std::uint32_t> i_, j_;
  std::vector<double> L0_, min_strain_;
  std::vector<std::uint8_t> opened_;
  double open_strain_ = 0;
};

/// What the disk measures need from the start of a run (positions, beams), kept by run_job.
/// The compression recorder is handed to the Simulation (recorder()) and read by measure().
class DiskRecorder {
 public:
  /// `compressive_strength_Pa` σ_c of the compressive measure (0: not measured).
  DiskRecorder(const nlohmann::json& scene, const Model& model, double compressive_strength_Pa);
  /// The recorder to add to the run's Simulation (once); measure() reads it.
  std::unique_ptr<Load> recorder();
  nlohmann::json measure(const Model& model) const;

 private:
  std::vector<double> x0_, y0_;
  std::vector<BeamEnds> initial_;
  DiskGeometry geometry_;
  double compressive_strength_Pa_ = 0, E_Pa_ = 0;
  std::unique_ptr<BondCompressionRecorder> pending_;
  const BondCompressionRecorder* recorder_ = nullptr;
};

}  // namespace brisance
