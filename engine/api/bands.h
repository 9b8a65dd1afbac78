#pragma once
// Radial band analysis of a blasted cylinder (seed Paper III Fig. 15, thesis Fig. 3.8a): the
// mass of single-particle fragments, and of small fragments (s ≤ small_max_particles), per
// concentric band around the cylinder axis.
//
// Band membership is by each particle's INITIAL distance from the axis (where the material came
// from, as Svahn's layered mortar cylinders record it), so callers take the radii from the
// Model before the run; a fragment spanning two bands contributes each particle's mass to the
// particle's own band. Replicas accumulate: add() once per packing, then to_json().
#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/analysis/fit_api.h"
#include "engine/model/particle_store.h"

namespace brisance {

/// Distance of every particle from the axis parallel to z through (axis_x, axis_y), in m.
std::vector<double> axial_distances_m(const ParticleStore& p, double axis_x_m = 0,
                                      double axis_y_m = 0);

class BandAccumulator {
 public:
  /// Bands [inner, e0), [e0, e1), …, [e_last, outer]; radii in mm. `edges_mm` must increase
  /// strictly and lie inside (inner, outer): throws InputError("/analysis/bands_mm", …)
  /// otherwise. An empty `edges_mm` gives one band. Particles inside `inner` (none in a scene
  /// built with that hole) count in the first band, those beyond `outer` in the last.
  BandAccumulator(double inner_mm, std::vector<double> edges_mm, double outer_mm,
                  std::uint64_t small_max_particles = 10);

  /// One packing: per particle its initial axial distance (m), mass (kg) and fragment id
  /// (index into `fragment_size`, the particle count of each fragment). Borrows the arrays.
  /// Throws InputError when the sizes disagree or a fragment id is out of range.
  void add(const std::vector<double>& distance0_m, const std::vector<double>& mass_kg,
           const std::vector<std::uint32_t>& fragment_of,
           const std::vector<std::uint64_t>& fragment_size);

  std::size_t band_of(double distance_m) const;
  std::size_t bands() const { return mass_kg_.size(); }
  double mass_kg(std::size_t b) const { return mass_kg_[b]; }
  double single_particle_mass_kg(std::size_t b) const { return single_kg_[b]; }
  double small_fragment_mass_kg(std::size_t b) const { return small_kg_[b]; }

  /// {"edges_mm", "small_fragment_max_particles", "membership", "layers": [{r_inner_mm,
  ///  r_outer_mm, particles, mass_kg, single_particle_mass_kg, small_fragment_mass_kg,
  ///  single_particle_fraction, small_fragment_fraction, single_particle_share}, …],
  ///  "single_particle_mass_kg", "outer_to_inner_single_particle_mass"}.
  /// Fractions are of the band's own mass; the share is of all single-particle mass. A ratio
  /// whose denominator is zero is null.
  nlohmann::json to_json() const;
  /// The sums so far, exactly (for a checkpoint between replicas), and back into an
  /// accumulator made for the same job.
  nlohmann::json sums() const;
  void restore_sums(const nlohmann::json& sums);

 private:
  std::vector<double> radii_mm_;  // inner, edges…, outer
  std::uint64_t small_max_;
  std::vector<double> mass_kg_, single_kg_, small_kg_;
  std::vector<std::uint64_t> particles_;
};

/// Band radii when analysis.bands_mm is absent (Paper III Fig. 15), mm.
inline constexpr double kDefaultBandEdges_mm[] = {30.0, 50.0};

/// What a validated job asks for: a cylinder scene gets bands at analysis.bands_mm between the
/// hole radius and the cylinder radius (InputError at /analysis/bands_mm/k for a given radius
/// outside them), or, when the field is absent, at the default radii that lie inside the
/// cylinder; any other scene none (the field is ignored there).
std::optional<BandAccumulator> bands_for_job(const nlohmann::json& validated_job);

/// One packing's outcome into `bands`: `distance0_m` from axial_distances_m() of the Model as
/// built (before the run), masses and fragment labels at the end of the run.
void add_packing(BandAccumulator& bands, const std::vector<double>& distance0_m,
                 const ParticleStore& p, const analysis::FragmentLabels& labels);

}  // namespace brisance
