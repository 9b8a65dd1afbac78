#include "server/routes.h"

#include <sstream>
#include <stdexcept>

#include "engine/common/error.h"
#include "server/api_error.h"
#include "server/auth.h"
#include "server/http/uri.h"
#include "server/json_body.h"
#include "server/sqlite_db.h"
#include "server/views.h"

namespace brisance::server {

namespace {

using Handler = Router::Handler;
using Params = QueryParams;

const char* kJson = "application/json";

void send_json(HttpResponse& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(dump_json(body), kJson);
}

/// The one place where exceptions become HTTP answers.
void answer_exception(HttpResponse& res) {
  try {
    throw;
  } catch (const ApiError& e) {
    res = error_response(e.status(), e.code(), e.what(), e.pointer());
    if (e.retry_after_s()) res.set_header("Retry-After", std::to_string(*e.retry_after_s()));
  } catch (const InputError& e) {
    res = error_response(400, "invalid_input", e.what(), e.pointer());
  } catch (const StoreError& e) {
    res = error_response(503, "store_unavailable", e.what());
    res.set_header("Retry-After", "5");
  } catch (const std::exception& e) {
    res = error_response(500, "internal", e.what());
  }
}

std::int64_t path_id(const HttpRequest& req) { return std::stoll(req.path_params.at(0)); }

Params params_of(const HttpRequest& req) {
  try {
    return parse_query(req.query);
  } catch (const std::invalid_argument& e) {
    throw ApiError(400, "invalid_parameter", e.what());
  }
}

bool wants_html(const HttpRequest& req) {
  std::string accept = req.header("Accept");
  auto html = accept.find("text/html");
  auto json = accept.find("application/json");
  return html != std::string::npos && (json == std::string::npos || html < json);
}

int int_param(const Params& params, const char* key, int fallback, long lo, long hi) {
  auto it = params.find(key);
  if (it == params.end()) return fallback;
  const std::string& v = it->second;
  try {
    std::size_t used = 0;
    long x = std::stol(v, &used);
    if (used == v.size() && x >= lo && x <= hi) return static_cast<int>(x);
  } catch (const std::exception&) {
  }
  throw ApiError(400, "invalid_parameter",
                 std::string(key) + "='" + v.substr(0, 40) + "' must be an integer from " +
                     std::to_string(lo) + " to " + std::to_string(hi),
                 key);
}

void transport_metrics(std::ostringstream& out, const HttpTransportStats& t) {
  auto gauge = [&](const char* name, const char* type, const char* help, auto value) {
    out << "# HELP " << name << " " << help << "\n# TYPE " << name << " " << type << "\n"
        << name << " " << value << "\n";
  };
  gauge("brisance_http_connections_open", "gauge", "Open client connections.",
        t.open_connections.load());
  gauge("brisance_http_connections_total", "counter", "Client connections accepted.",
        t.connections_accepted.load());
  gauge("brisance_http_connections_refused_total", "counter",
        "Connections answered 503 because --max-connections were open.",
        t.connections_refused.load());
  gauge("brisance_http_header_timeouts_total", "counter",
        "Requests whose headers did not arrive within --header-timeout.", t.header_timeouts.load());
  gauge("brisance_http_body_timeouts_total", "counter",
        "Requests whose body did not arrive within --body-timeout.", t.body_timeouts.load());
  gauge("brisance_http_bodies_too_large_total", "counter",
        "Requests refused with 413 (--max-body).", t.bodies_too_large.load());
  gauge("brisance_http_malformed_requests_total", "counter",
        "Requests refused as malformed HTTP (400, 431).", t.malformed_requests.load());
  gauge("brisance_http_busy_total", "counter",
        "Requests answered 503 because every handler thread was busy.", t.busy_refusals.load());
}

}  // namespace

HttpResponse error_response(int status, const std::string& code, const std::string& message,
                            const std::string& pointer) {
  HttpResponse res;
  send_json(res, status, {{"error", code}, {"pointer", pointer}, {"message", message}});
  return res;
}

HttpServer::Handler make_request_handler(const Router& router, HttpOptions options) {
  return [&router, options = std::move(options)](const HttpRequest& in, HttpResponse& res) {
    if (options.token && !has_token(in, *options.token)) {
      res = error_response(401, "unauthorized",
                           "this service needs the header 'Authorization: Bearer <token>' (a "
                           "browser may log in with any user name and the token as password)",
                           "Authorization");
      res.headers.emplace_back("WWW-Authenticate", "Bearer");
      res.headers.emplace_back("WWW-Authenticate", "Basic realm=\"brisance\", charset=\"UTF-8\"");
      return;
    }
    Router::Match m = router.match(in.method, in.path);
    if (m.kind == Router::Match::Kind::no_path) {
      res = error_response(404, "not_found", "no route " + in.method + " " + in.path.substr(0, 200));
      return;
    }
    if (m.kind == Router::Match::Kind::no_method) {
      res = error_response(405, "method_not_allowed",
                           in.method + " is not allowed on " + in.path.substr(0, 200) +
                               "; allowed: " + m.allow);
      res.set_header("Allow", m.allow);
      return;
    }
    HttpRequest req = in;
    req.path_params = std::move(m.params);
    try {
      (*m.handler)(req, res);
    } catch (...) {
      answer_exception(res);
    }
  };
}

void register_routes(Router& router, JobService& service, FitService& fits,
                     HttpCounters& counters, const HttpTransportStats* transport) {
  auto add = [&](const std::string& method, const std::string& path, Handler h) {
    router.add(method, path, std::move(h));
  };

  add("GET", "/healthz", [&](const HttpRequest&, HttpResponse& res) {
    send_json(res, 200, service.health());
  });
  add("GET", "/metrics", [&, transport](const HttpRequest&, HttpResponse& res) {
    std::ostringstream out;
    out << service.metrics_text();
    out << "# HELP brisance_http_responses_total HTTP responses by status class.\n"
        << "# TYPE brisance_http_responses_total counter\n";
    for (int c = 1; c <= 5; ++c)
      out << "brisance_http_responses_total{class=\"" << c << "xx\"} "
          << counters.by_class[static_cast<std::size_t>(c)].load() << "\n";
    if (transport) transport_metrics(out, *transport);
    res.set_content(out.str(), "text/plain; version=0.0.4");
  });

  add("POST", "/v1/jobs", [&](const HttpRequest& req, HttpResponse& res) {
    const std::string type = media_type(req.header("Content-Type"));
    if (!type.empty() && type != "application/json")
      throw ApiError(415, "unsupported_media_type",
                     "Content-Type '" + req.header("Content-Type").substr(0, 100) +
                         "' is not accepted; a job is sent as application/json "
                         "(curl -H 'Content-Type: application/json' -d @job.json)",
                     "Content-Type");
    std::optional<std::string> key;
    if (req.header_count("Idempotency-Key") > 1)
      throw ApiError(400, "invalid_header", "Idempotency-Key is given more than once",
                     "Idempotency-Key");
    if (req.has_header("Idempotency-Key")) key = req.header("Idempotency-Key");
    Submission s = service.submit(req.body, key);
    res.set_header("Location", job_path(s.job.id));
    send_json(res, s.created ? 202 : 200, job_ack_json(s.job));
  });
  add("GET", "/v1/jobs", [&](const HttpRequest& req, HttpResponse& res) {
    const Params params = params_of(req);
    for (const auto& [k, v] : params) {
      if (k != "state" && k != "after" && k != "limit")
        throw ApiError(400, "invalid_parameter",
                       "unknown query parameter '" + k.substr(0, 40) +
                           "'; allowed: state, after, limit",
                       k.substr(0, 40));
      if (params.count(k) > 1)
        throw ApiError(400, "invalid_parameter", "query parameter " + k + " is given more than once", k);
    }
    std::optional<std::string> state;
    if (auto it = params.find("state"); it != params.end()) state = it->second;
    int limit = int_param(params, "limit", 100, 1, 1000);
    std::int64_t after = int_param(params, "after", 0, 0, 2'000'000'000);
    auto jobs = service.list(state, after, limit);
    nlohmann::json out = {{"jobs", nlohmann::json::array()}, {"next", nullptr}};
    for (const auto& j : jobs) out["jobs"].push_back(job_json({j, std::nullopt}));
    if (static_cast<int>(jobs.size()) == limit) {
      std::string next = "/v1/jobs?after=" + std::to_string(jobs.back().id) +
                         "&limit=" + std::to_string(limit);
      if (state) next += "&state=" + *state;
      out["next"] = next;
    }
    send_json(res, 200, out);
  });
  auto page = [&](std::int64_t id, HttpResponse& res) {
    JobStatus st = service.status(id);
    nlohmann::json result;
    std::optional<std::string> svg;
    if (st.job.state == JobState::succeeded) {
      result = service.result(id);
      svg = service.plot_svg(id);
    }
    res.set_content(job_page_html(st, result, svg), "text/html; charset=utf-8");
  };
  add("GET", "/v1/jobs/{id}", [&, page](const HttpRequest& req, HttpResponse& res) {
    if (wants_html(req)) return page(path_id(req), res);
    send_json(res, 200, job_json(service.status(path_id(req))));
  });
  add("GET", "/v1/jobs/{id}/page", [&, page](const HttpRequest& req, HttpResponse& res) {
    page(path_id(req), res);
  });
  add("DELETE", "/v1/jobs/{id}", [&](const HttpRequest& req, HttpResponse& res) {
    JobRecord j = service.cancel(path_id(req));
    send_json(res, 202, job_json({j, std::nullopt}));
  });
  add("GET", "/v1/jobs/{id}/result", [&](const HttpRequest& req, HttpResponse& res) {
    send_json(res, 200, service.result(path_id(req)));
  });
  add("GET", "/v1/jobs/{id}/fsd.csv", [&](const HttpRequest& req, HttpResponse& res) {
    res.set_content(service.fsd_csv(path_id(req)), "text/csv");
  });
  add("GET", "/v1/jobs/{id}/mpf.csv", [&](const HttpRequest& req, HttpResponse& res) {
    res.set_content(service.mpf_csv(path_id(req)), "text/csv");
  });
  add("GET", "/v1/jobs/{id}/plot.svg", [&](const HttpRequest& req, HttpResponse& res) {
    res.set_content(service.plot_svg(path_id(req)), "image/svg+xml");
  });
  add("GET", "/v1/results", [&](const HttpRequest& req, HttpResponse& res) {
    send_json(res, 200, service.query_results(params_of(req)));
  });
  add("POST", "/v1/fits", [&](const HttpRequest& req, HttpResponse& res) {
    send_json(res, 200, fits.fit(req.body, req.header("Content-Type"), params_of(req)));
  });
}

}  // namespace brisance::server
