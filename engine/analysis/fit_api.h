#pragma once
// Public entry points of the fragment size analysis: what `brisance run`, `brisance fit` and the
// job service call. Everything here works on plain numbers; nothing depends on the kernel.
//
// The JSON objects returned follow DESIGN §7 (`fragments`, `fit`, `regions`). No value in them is
// ever NaN or infinite: a quantity the data cannot support is null (with a warning), and a fit
// that failed carries "status" and "reason".
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace brisance::analysis {

struct FitOptions {
  /// Region windows as bin edges in mm: a point is used when its whole bin lies inside.
  /// An absent window is found automatically (see regions.h); one given fixes that region.
  std::optional<std::pair<double, double>> fine_mm, inter_mm;
  int regions = 2;  ///< 1 (one power law), 2 (fine, intermediate), 3 (+ boulders)
  /// Sieve data: where an automatic break may end the fine region before others are looked at
  /// (mm); the thesis's Table E range by default, nullopt for no preference.
  std::optional<std::pair<double, double>> table_e_mm = std::make_pair(0.25, 2.0);
  /// Sieve data only: rows removed before the transform (mesh sizes in mm), echoed in the result.
  std::vector<double> drop_rows_mm;
  /// Sieve data only: overrides the smallest mesh (meshes below it are dropped).
  std::optional<double> x_min_mm;
  std::string law = "auto";  ///< "auto" | "eq3_1" | "eq3_2" | "none"
};

/// Union-find over intact beams. Particles never joined are single-particle fragments.
/// fragment_of[p] is a dense fragment id (0..size.size()-1, numbered in order of the lowest
/// particle index of each fragment); size[f] is its particle count.
struct FragmentLabels {
  std::vector<std::uint32_t> fragment_of;
  std::vector<std::uint64_t> size;
};
/// Borrows the arrays; `intact` may be null (all beams intact). Throws InputError when a beam
/// end is out of range.
FragmentLabels label_fragments(std::size_t n_particles, const std::uint32_t* end_i,
                               const std::uint32_t* end_j, const std::uint8_t* intact,
                               std::size_t n_beams);

/// From per-fragment particle counts and volumes (m³). Region windows (mm) select n(s) bins by
/// x = grain · s^{1/3}, grain = volume-equivalent diameter of the mean particle volume.
/// Result:
/// {"fragments":{count, largest_mass_fraction, n_s:[[s,n],...], mpf:[[x_mm,fraction],...]},
///  "fit":{...}, "regions":{...}, "swebrec":{...}}. Throws InputError on inconsistent input.
nlohmann::json analyze_fragments(const std::vector<std::uint64_t>& fragment_size_particles,
                                 const std::vector<double>& fragment_volume_m3,
                                 const FitOptions& options);

/// Sieving CSV `mesh_mm,mpf_percent` → {"n_s", "fit", "regions", "swebrec", "sieve"}.
/// Throws InputError naming the row and field of the first bad value.
nlohmann::json fit_sieve_text(const std::string& csv_text, const FitOptions& options);

/// n(s) given directly as [[s,n],...] (unit weights, point values) → {"n_s","fit","regions"}.
/// Windows are interpreted in s (not mm) here, since there is no length scale.
nlohmann::json fit_ns_json(const nlohmann::json& n_s, const FitOptions& options);

/// log-log n(s) with the data, the fitted law, its terms and the region lines; and MPF(x) with
/// the Swebrec fit when the analysis has an MPF. Takes the object returned above.
std::string plot_svg(const nlohmann::json& analysis);

}  // namespace brisance::analysis
