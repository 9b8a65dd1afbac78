#pragma once
// The panels of the fragment size plots, for `brisance fit --plot` (plot_svg, fit_api.h) and
// `brisance plot DIR`: n(s) with the data, the fitted law, its labelled terms and the region
// regressions; MPF(x) with the Swebrec fits.
#include <nlohmann/json.hpp>

#include "engine/analysis/svg_chart.h"

namespace brisance::analysis {

/// `analysis` is what analyze_fragments or fit_sieve_text return, or a run's result.json (n(s)
/// and MPF under "fragments").
ChartPanel ns_panel(const nlohmann::json& analysis);
ChartPanel mpf_panel(const nlohmann::json& analysis);

}  // namespace brisance::analysis
