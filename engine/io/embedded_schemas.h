#pragma once
// The JSON Schemas of schemas/, compiled in at build time (engine/CMakeLists.txt,
// "io: embedded schemas") so the binary validates jobs from any working directory.

namespace brisance::embedded {

extern const char* const job_schema_json;     ///< schemas/job.schema.json, verbatim
extern const char* const result_schema_json;  ///< schemas/result.schema.json, verbatim

}  // namespace brisance::embedded
