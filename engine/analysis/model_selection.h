#pragma once
// Fits every admissible variant of the requested law(s) and picks one by AICc ("model no more
// than the data need"); produces the `fit` object of DESIGN §7.
#include <string>

#include <nlohmann/json.hpp>

#include "engine/analysis/laws.h"
#include "engine/analysis/ns_data.h"
#include "engine/analysis/regions.h"

namespace brisance::analysis {

/// Starting values for the LM fits from the straight-line region fits (or one line through all
/// points when the regions failed).
Seeds seeds_from_regions(const NsData& data, const RegionAnalysis& regions);

/// `law`: "auto" (Eq. 3.1 and Eq. 3.2 variants), "eq3_1", "eq3_2" or "none".
/// Variants: Eq. 3.1 crushing + intermediate (± boulders); Eq. 3.2 fines + intermediate
/// (± boulders), fines + boulders, fines alone (the Table IV form). Never contains NaN;
/// failures have status/reason.
nlohmann::json fit_and_select(const NsData& data, const std::string& law,
                              const RegionAnalysis& regions);

}  // namespace brisance::analysis
