#pragma once
// The `estimators` object of a result: the thesis's own estimators (estimators_ns.h,
// estimators_mpf.h) as JSON, each naming the passage it follows. Errors a fit cannot give are
// null; a failed estimator carries "status": "failed" and "reason".
#include <cstdint>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/analysis/ns_data.h"

namespace brisance::analysis {

/// The fines window of fragment lists (s, particles): Table IV's fines and their cut-off.
inline constexpr double kFinesMaxParticles = 100;

/// From a fragment list: its n(s) `d`, each fragment's volume-equivalent diameter, volume and
/// particle count. r_grain of Eq. 3 is the smallest single-particle fragment's diameter (the
/// mean-particle diameter `grain_mm` when there is none).
nlohmann::json fragment_estimators(const NsData& d, const std::vector<double>& diameter_mm,
                                   const std::vector<double>& volume,
                                   const std::vector<std::uint64_t>& particles, double grain_mm);

/// From sieving data: n(s) `d` (s = (x/x_min)³) with the fines regression over `fines_s`
/// (the fine region's s range), and the MPF curve (mm, fraction 0–1) for Eq. 3 with
/// r_grain = x_min. The crushing slope does not apply (its s counts grains of a simulation).
nlohmann::json sieve_estimators(const NsData& d, std::pair<double, double> fines_s,
                                const std::vector<std::pair<double, double>>& mpf);

}  // namespace brisance::analysis
