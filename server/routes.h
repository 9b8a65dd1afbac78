#pragma once
// HTTP routes: thin handlers that translate requests to JobService / FitService calls and
// answers back. Errors are shaped in one place (JSON {error, pointer, message}); the token is
// checked before routing; unknown paths are 404, known paths under another method 405 + Allow.
#include <array>
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "server/fit_service.h"
#include "server/http/http_server.h"
#include "server/http/router.h"
#include "server/job_service.h"

namespace brisance::server {

struct HttpOptions {
  std::optional<std::string> token;  ///< when set, every request must carry it (server/auth.h)
};

/// Responses by status class (1xx…5xx), counted as they are written, for /metrics.
struct HttpCounters {
  std::array<std::atomic<std::uint64_t>, 6> by_class{};
  void count(int status) {
    int cls = status / 100;
    if (cls >= 1 && cls <= 5) by_class[static_cast<std::size_t>(cls)]++;
  }
};

/// The JSON error answer {error, pointer, message}.
HttpResponse error_response(int status, const std::string& code, const std::string& message,
                            const std::string& pointer = "");

/// Registers every route on `router`. The referenced objects must outlive the router;
/// `transport` (may be null) adds the connection counters to /metrics.
void register_routes(Router& router, JobService& jobs, FitService& fits, HttpCounters& counters,
                     const HttpTransportStats* transport);

/// What the transport calls for each complete request: token check, routing, error shaping.
HttpServer::Handler make_request_handler(const Router& router, HttpOptions options);

}  // namespace brisance::server
