#pragma once
// The fit options (FitOptions) from their two outside forms, parsed in one place so that
// `brisance fit`, POST /v1/fits and a job's `analysis` accept the same values with the same
// messages:
// - text, one option at a time: a command-line value (`--fine 0:0.25`) or a URL query value
//   (`fine=0:0.25`);
// - JSON: a job's `analysis` object (schemas/job.schema.json), keys ending in their unit.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "engine/analysis/fit_api.h"

namespace brisance::analysis {

/// Sets the option `name` from its text `value`. Names: fine, inter (LO:HI in mm), regions
/// (1|2|3), table_e (LO:HI or none), drop_row (a mesh in mm; each call adds one), x_min (mm),
/// law (auto|eq3_1|eq3_2|none). `shown` is how the caller's user spelled the option
/// (`--table-e`, `table_e`); messages and the InputError pointer use it. Returns false for an
/// unknown name (nothing set).
bool set_fit_option(FitOptions& options, std::string_view name, const std::string& value,
                    const std::string& shown);

/// Whether set_fit_option knows `name`.
bool is_fit_option(std::string_view name);

/// The names set_fit_option knows, for "allowed: ..." messages.
extern const char* const kFitOptionNames;

/// From a JSON object with any of: fit (law), fine_mm, inter_mm, table_e_mm ([lo, hi] or
/// null), drop_rows_mm, x_min_mm ([lo, hi] arrays, numbers in mm), regions. Other keys are
/// ignored (a job's analysis object holds more). Throws InputError at `pointer`/key.
FitOptions fit_options_from_json(const nlohmann::json& object, const std::string& pointer);

}  // namespace brisance::analysis
