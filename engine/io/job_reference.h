#pragma once
// The job reference (docs/job_reference.md), generated from schemas/job.schema.json so that it
// cannot drift from what the engine accepts: every field with its default, what it allows,
// when it applies and its description. `brisance schema job --markdown` prints it.
#include <string>

namespace brisance {

std::string job_reference_markdown();

}  // namespace brisance
