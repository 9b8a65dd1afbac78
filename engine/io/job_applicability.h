#pragma once
// Which job fields matter for which jobs (schemas/job.schema.json, "x-applies-when"): a
// borehole's fields do nothing in a crack-cube job, a cylinder's diameter nothing in a box.
#include <string>

#include <nlohmann/json.hpp>

namespace brisance {

/// Whether the field at JSON pointer `pointer` applies to the validated `job`: every condition
/// of its entry holds (no entry: it always applies).
bool field_applies(const nlohmann::json& job, const std::string& pointer);

/// The validated job without the fields that do not apply to it, for the result's echo. The
/// fields left out take no part in the run, so the echo, validated again, runs the same
/// simulation.
nlohmann::json applicable_job(const nlohmann::json& validated_job);

/// The conditions of `pointer` in words ("load.kind is borehole and scene.kind is cylinder"),
/// or "" when the field always applies. For the job reference.
std::string applies_when_text(const std::string& pointer);

}  // namespace brisance
