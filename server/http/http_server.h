#pragma once
// The HTTP/1.1 transport of the service (Boost.Beast on one Asio I/O thread). Connections are
// read asynchronously, so a slow or idle client holds a socket, never a thread: handler threads
// only ever see complete, size-checked requests. Every stage has a limit:
//   connections  at most max_connections open; beyond them a few more may still ask
//                GET /healthz (anything else: 503 with Retry-After), the rest are closed
//   headers      max_header_bytes, all of them within header_timeout_s (431 / 408)
//   body         max_body_bytes counted while reading, whatever the transfer encoding; an
//                over-limit Content-Length is refused from the header alone (413); the whole
//                body within body_timeout_s (408)
//   keep-alive   idle connections are closed after idle_timeout_s; at most
//                max_requests_per_connection requests on one connection
//   handlers     handler_threads threads, at most max_pending_requests waiting (503 beyond)
//   responses    written within write_timeout_s
// stop() stops accepting, closes idle and half-read connections at once, lets requests in
// flight finish for a bounded drain time, then closes everything.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "server/http/http_message.h"

namespace brisance::server {

struct HttpLimits {
  std::size_t max_body_bytes = 1 << 20;
  std::size_t max_header_bytes = 16 << 10;
  double header_timeout_s = 10;
  double body_timeout_s = 30;
  double idle_timeout_s = 5;
  double write_timeout_s = 10;
  int max_connections = 256;
  int max_requests_per_connection = 1000;
  int handler_threads = 4;
  int max_pending_requests = 64;
};

/// Counters of what the transport refused or closed, for /metrics.
struct HttpTransportStats {
  std::atomic<std::int64_t> open_connections{0};
  std::atomic<std::uint64_t> connections_accepted{0};
  std::atomic<std::uint64_t> connections_refused{0};  ///< over max_connections, not /healthz
  std::atomic<std::uint64_t> header_timeouts{0};
  std::atomic<std::uint64_t> body_timeouts{0};
  std::atomic<std::uint64_t> bodies_too_large{0};
  std::atomic<std::uint64_t> malformed_requests{0};
  std::atomic<std::uint64_t> busy_refusals{0};  ///< over max_pending_requests
};

class HttpServer {
 public:
  using Handler = std::function<void(const HttpRequest&, HttpResponse&)>;
  /// The answer for a refusal made before any route runs (status, error code, message).
  using ErrorResponder =
      std::function<HttpResponse(int status, const std::string& code, const std::string& message)>;
  /// Called with the status of every response written (for counters).
  using ResponseObserver = std::function<void(int status)>;

  HttpServer(HttpLimits limits, Handler handler, ErrorResponder error, ResponseObserver observe);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// Binds `host`:`port` (0: any free port); returns the port. Throws std::runtime_error.
  int bind(const std::string& host, int port);
  /// True when the bound address is a loopback address (127.0.0.0/8, ::1).
  bool bound_to_loopback() const;
  /// Starts the I/O thread and the handler threads; requests are accepted from here on.
  void start();
  /// Stops as described above; waits at most about `drain_s` for requests in flight.
  /// Idempotent.
  void stop(double drain_s);

  const HttpTransportStats& stats() const;
  const HttpLimits& limits() const;

  struct Impl;  ///< opaque: the Asio state (connections reach it)

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace brisance::server
