#pragma once
// HTTP routes: thin handlers that translate requests to JobService calls and answers back.
// Errors are shaped in one place (JSON {error, pointer, message}); auth is a pre-routing hook.
#include <atomic>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <httplib.h>

#include "server/job_service.h"

namespace brisance::server {

/// One registered route, in OpenAPI path form ("/v1/jobs/{id}").
struct RouteSpec {
  std::string method;
  std::string path;
};

struct HttpOptions {
  std::optional<std::string> token;  ///< when set, every request needs Authorization: Bearer T
  std::size_t max_body_bytes = 1 << 20;
};

/// Responses by status class (1xx…5xx), counted by the logger hook for /metrics.
struct HttpCounters {
  std::array<std::atomic<std::uint64_t>, 6> by_class{};
};

/// Registers every route and the hooks on `svr`; returns the routes in registration order.
/// `service` and `counters` must outlive the server.
std::vector<RouteSpec> register_routes(httplib::Server& svr, JobService& service,
                                       HttpCounters& counters, const HttpOptions& options);

}  // namespace brisance::server
