#pragma once
// `--set key.path=value`: change one job field by its dotted path, so sweeps need no copies
// of job files.
#include <string>

#include <nlohmann/json.hpp>

namespace brisance {

/// Applies `assignment` ("scene.particle_diameter_mm=0.05") to `job` before validation.
/// The value is parsed as JSON when it parses (numbers, true/false, null, arrays, objects,
/// quoted strings), else taken as a plain string (`scene.packing=random`). Missing
/// intermediate objects are created. A numeric segment indexes an array
/// (`scene.size_mm.0=2`); when that array is absent, it starts as the schema default.
/// Throws InputError("--set", ...) for a malformed assignment or an impossible path; it does
/// not check the field exists — validate_job() does, and names it.
void apply_override(nlohmann::json& job, const std::string& assignment);

}  // namespace brisance
