#pragma once
// How the sub-commands that take a JOB.json (run, pack, sweep) read it: the file (or stdin for
// "-"), the --set overrides, a relative scene.packing_file made absolute (so the job names the
// same file from any folder, e.g. when it is resumed), then validation with defaults filled.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace brisance {

/// The job as written, with `sets` applied ("dotted.path=value"), not yet validated.
nlohmann::json read_job_with_overrides(const std::string& path, const std::vector<std::string>& sets);

/// read_job_with_overrides, then validate_job. Throws InputError naming the field.
nlohmann::json load_job(const std::string& path, const std::vector<std::string>& sets);

}  // namespace brisance
