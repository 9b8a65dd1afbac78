#pragma once
// Writing result documents (schemas/result.schema.json) and the pieces every result carries.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace brisance {

/// Writes `result` to `dir`/result.json atomically (json_file.h), creating `dir`. Returns the
/// path written. Does not validate: a failed run's partial result must still be written.
std::filesystem::path write_result(const std::filesystem::path& dir, const nlohmann::json& result);

/// The `provenance` object of a result: version, git_commit (of the build), seed (of the
/// job), threads (actually used) and job_hash (job_schema.h) of `validated_job`.
nlohmann::json make_provenance(const nlohmann::json& validated_job, int threads);

/// A job name made safe as one path component: [A-Za-z0-9._-] kept, runs of anything else
/// become one '_', no leading '.' or '_'; "unnamed" when nothing is left. Used for runs/<name>.
std::string sanitize_name(const std::string& name);

}  // namespace brisance
