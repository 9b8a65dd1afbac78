#pragma once
// How jobs look to clients: the JSON status document, the links, and the HTML page.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/job_service.h"

namespace brisance::server {

std::string job_path(std::int64_t id);  ///< "/v1/jobs/42"
nlohmann::json job_links(std::int64_t id);
/// The status document of GET /v1/jobs/{id}: state, progress 0–1, simulated µs, ETA, timings,
/// error reason, links. Live progress (from the worker) wins over the stored one.
nlohmann::json job_json(const JobStatus& status);
/// The short form returned by POST /v1/jobs and DELETE: {id, state, links}.
nlohmann::json job_ack_json(const JobRecord& job);
/// A self-contained page (no scripts, no external resources): state, progress and, once the job
/// has succeeded, the n(s)/MPF plot inline. Refreshes itself while the job is not finished.
/// `result` is the result document of a succeeded job (for the fit summary), else null.
std::string job_page_html(const JobStatus& status, const nlohmann::json& result,
                          const std::optional<std::string>& plot_svg);
std::string html_escape(const std::string& s);
/// What a user can do about a failed or cancelled job, from its reason; "" when nothing
/// specific is known.
std::string failure_hint(const std::string& error);

}  // namespace brisance::server
