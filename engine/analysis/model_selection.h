#pragma once
// Fits every admissible variant of the requested law(s) and picks one by AICc ("model no more
// than the data need"); produces the `fit` object of DESIGN §7.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/analysis/laws.h"
#include "engine/analysis/ns_data.h"
#include "engine/analysis/regions.h"

namespace brisance::analysis {

/// Starting values for the LM fits from the straight-line region fits (or one line through all
/// points when the regions failed).
Seeds seeds_from_regions(const NsData& data, const RegionAnalysis& regions);

/// What the selection rule needs of one fitted variant.
struct SelectionCandidate {
  double aicc = 0;
  int n_params = 0;
  bool admissible = false;  ///< fitted, finite AICc, and its terms identified in the data
  bool converged = false;
};

/// The rule of fit_and_select: the lowest AICc among the admissible converged candidates (among
/// all admissible ones when none converged), then parsimony — the fewest parameters among those
/// within ΔAICc ≤ 2 of it. Index into `c`, −1 when none is admissible.
int select_variant(const std::vector<SelectionCandidate>& c);

/// `law`: "auto" (Eq. 3.1 and Eq. 3.2 variants), "eq3_1", "eq3_2" or "none".
/// Variants: Eq. 3.1 crushing + intermediate (± boulders); Eq. 3.2 fines + intermediate
/// (± boulders), fines + boulders, fines alone (the Table IV form). Never contains NaN;
/// failures have status/reason.
nlohmann::json fit_and_select(const NsData& data, const std::string& law,
                              const RegionAnalysis& regions);

}  // namespace brisance::analysis
