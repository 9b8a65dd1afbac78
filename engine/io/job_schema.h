#pragma once
// Validation of job and result documents against schemas/job.schema.json and
// schemas/result.schema.json (embedded at build time), default filling and the job hash.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace brisance {

/// Validates `job` against the job schema and the cross-field rules the schema cannot state
/// (run.dt_safety > 1 needs unsafe; analysis windows lo < hi; borehole narrower than the
/// cylinder). Returns a copy with every schema default filled in, recursively, and every
/// "number" field stored as a double (so 10 and 10.0 give the same job and the same hash).
/// Throws InputError(pointer, message) for the first problem found: `pointer` is the JSON
/// pointer of the offending field (for an unknown field, of the unknown key itself) and the
/// message names the field, the bad value and what is allowed.
nlohmann::json validate_job(const nlohmann::json& job);

/// Checks a result document against the result schema. Returns one line per problem
/// ("<pointer>: <what is wrong>"); empty means valid.
std::vector<std::string> validate_result(const nlohmann::json& result);

/// Stable identifier of a validated job: FNV-1a 64 of its canonical dump (keys sorted, no
/// whitespace), as 16 lower-case hex digits. Independent of the key order of the input.
std::string job_hash(const nlohmann::json& validated_job);

/// The parsed job schema (for tools: documentation, defaults lookup).
const nlohmann::json& job_schema();
/// The parsed result schema.
const nlohmann::json& result_schema();

/// The subschema of the job schema describing the field at `pointer` (walking "properties"
/// and "items"), or nullptr when the schema has no such field.
const nlohmann::json* job_subschema(const std::string& pointer);

/// What the field at `pointer` allows, in the words of the error messages ("a number > 0 and
/// <= 1000 (mm)", "one of \"box\", \"cylinder\""); "" for no such field.
std::string job_field_allowed_text(const std::string& pointer);

}  // namespace brisance
