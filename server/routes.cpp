#include "server/routes.h"

#include <regex>
#include <sstream>

#include "engine/common/error.h"
#include "server/api_error.h"
#include "server/sqlite_db.h"
#include "server/views.h"

namespace brisance::server {

namespace {

using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;

const char* kJson = "application/json";

void send_json(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(body.dump(), kJson);
}

void send_error(httplib::Response& res, int status, const std::string& code,
                const std::string& pointer, const std::string& message) {
  send_json(res, status, {{"error", code}, {"pointer", pointer}, {"message", message}});
}

/// The one place where exceptions become HTTP answers.
Handler guarded(Handler h) {
  return [h = std::move(h)](const httplib::Request& req, httplib::Response& res) {
    try {
      h(req, res);
    } catch (const ApiError& e) {
      send_error(res, e.status(), e.code(), e.pointer(), e.what());
    } catch (const InputError& e) {
      send_error(res, 400, "invalid_input", e.pointer(), e.what());
    } catch (const StoreError& e) {
      send_error(res, 503, "store_unavailable", "", e.what());
    } catch (const std::exception& e) {
      send_error(res, 500, "internal", "", e.what());
    }
  };
}

std::int64_t path_id(const httplib::Request& req) {
  try {
    return std::stoll(req.matches[1].str());
  } catch (const std::exception&) {
    throw ApiError(404, "not_found", "no job with id " + req.matches[1].str());
  }
}

std::string percent_decode(std::string_view s) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
      out += static_cast<char>(hex(s[i + 1]) * 16 + hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// The query string of the raw target, split at the first '=' of each pair. (httplib keeps only
// the text after the last '=', so "scene=a=b" would arrive as scene=b and hide what was sent.)
std::multimap<std::string, std::string> params_of(const httplib::Request& req) {
  std::multimap<std::string, std::string> out;
  auto q = req.target.find('?');
  if (q == std::string::npos) return out;
  std::string_view rest(req.target);
  rest.remove_prefix(q + 1);
  while (!rest.empty()) {
    auto amp = rest.find('&');
    std::string_view pair = rest.substr(0, amp);
    rest = amp == std::string_view::npos ? std::string_view() : rest.substr(amp + 1);
    if (pair.empty()) continue;
    auto eq = pair.find('=');
    std::string key = percent_decode(pair.substr(0, eq));
    std::string value = eq == std::string_view::npos ? "" : percent_decode(pair.substr(eq + 1));
    out.emplace(std::move(key), std::move(value));
  }
  return out;
}

bool wants_html(const httplib::Request& req) {
  std::string accept = req.get_header_value("Accept");
  auto html = accept.find("text/html");
  auto json = accept.find("application/json");
  return html != std::string::npos && (json == std::string::npos || html < json);
}

using Params = std::multimap<std::string, std::string>;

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
                 std::string(key) + "='" + v + "' must be an integer from " + std::to_string(lo) +
                     " to " + std::to_string(hi),
                 key);
}

// Constant time in the expected token's length, so timing does not reveal a matching prefix.
bool same_token(const std::string& given, const std::string& expected) {
  std::size_t diff = given.size() ^ expected.size();
  for (std::size_t i = 0; i < expected.size(); ++i)
    diff |= static_cast<unsigned char>(expected[i] ^ (i < given.size() ? given[i] : '\0'));
  return diff == 0;
}

const char* status_code_name(int status) {
  switch (status) {
    case 400: return "bad_request";
    case 401: return "unauthorized";
    case 404: return "not_found";
    case 405: return "method_not_allowed";
    case 413: return "payload_too_large";
    case 414: return "uri_too_long";
    case 416: return "range_not_satisfiable";
    case 503: return "unavailable";
    default: return status >= 500 ? "internal" : "error";
  }
}

}  // namespace

std::vector<RouteSpec> register_routes(httplib::Server& svr, JobService& service,
                                       HttpCounters& counters, const HttpOptions& options) {
  std::vector<RouteSpec> routes;
  // "{id}" in the documented path becomes a digits-only capture in the route regex.
  auto add = [&](const std::string& method, const std::string& path, Handler h) {
    std::string pattern = std::regex_replace(path, std::regex(R"(\{id\})"), R"((\d+))");
    pattern = std::regex_replace(pattern, std::regex(R"(\.)"), R"(\.)");
    Handler g = guarded(std::move(h));
    if (method == "GET") svr.Get(pattern, g);
    else if (method == "POST") svr.Post(pattern, g);
    else if (method == "DELETE") svr.Delete(pattern, g);
    routes.push_back({method, path});
  };

  svr.set_payload_max_length(options.max_body_bytes);
  if (options.token) {
    std::string expected = "Bearer " + *options.token;
    svr.set_pre_routing_handler([expected](const httplib::Request& req, httplib::Response& res) {
      if (same_token(req.get_header_value("Authorization"), expected))
        return httplib::Server::HandlerResponse::Unhandled;
      res.set_header("WWW-Authenticate", "Bearer");
      send_error(res, 401, "unauthorized", "Authorization",
                 "this service needs the header 'Authorization: Bearer <token>'");
      return httplib::Server::HandlerResponse::Handled;
    });
  }
  // httplib's own refusals (unknown route, body over the limit, bad request line) get the same
  // JSON shape as ours; answers that already carry a body are left alone.
  svr.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    std::string message = res.status == 404   ? "no route " + req.method + " " + req.path
                          : res.status == 413 ? "the body is larger than the limit (--max-body)"
                                              : "HTTP status " + std::to_string(res.status);
    send_error(res, res.status, status_code_name(res.status), "", message);
  });
  svr.set_logger([&counters](const httplib::Request&, const httplib::Response& res) {
    int cls = res.status / 100;
    if (cls >= 1 && cls <= 5) counters.by_class[static_cast<std::size_t>(cls)]++;
  });

  add("GET", "/healthz", [&](const httplib::Request&, httplib::Response& res) {
    send_json(res, 200, service.health());
  });
  add("GET", "/metrics", [&](const httplib::Request&, httplib::Response& res) {
    std::ostringstream out;
    out << service.metrics_text();
    out << "# HELP brisance_http_responses_total HTTP responses by status class.\n"
        << "# TYPE brisance_http_responses_total counter\n";
    for (int c = 1; c <= 5; ++c)
      out << "brisance_http_responses_total{class=\"" << c << "xx\"} "
          << counters.by_class[static_cast<std::size_t>(c)].load() << "\n";
    res.set_content(out.str(), "text/plain; version=0.0.4");
  });

  add("POST", "/v1/jobs", [&](const httplib::Request& req, httplib::Response& res) {
    std::optional<std::string> key;
    if (req.has_header("Idempotency-Key")) key = req.get_header_value("Idempotency-Key");
    Submission s = service.submit(req.body, key);
    res.set_header("Location", job_path(s.job.id));
    send_json(res, s.created ? 202 : 200, job_ack_json(s.job));
  });
  add("GET", "/v1/jobs", [&](const httplib::Request& req, httplib::Response& res) {
    const Params params = params_of(req);
    for (const auto& [k, v] : params) {
      if (k != "state" && k != "after" && k != "limit")
        throw ApiError(400, "invalid_parameter",
                       "unknown query parameter '" + k + "'; allowed: state, after, limit", k);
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
  auto page = [&](std::int64_t id, httplib::Response& res) {
    JobStatus st = service.status(id);
    nlohmann::json result;
    std::optional<std::string> svg;
    if (st.job.state == JobState::succeeded) {
      result = service.result(id);
      svg = service.plot_svg(id);
    }
    res.set_content(job_page_html(st, result, svg), "text/html; charset=utf-8");
  };
  add("GET", "/v1/jobs/{id}", [&, page](const httplib::Request& req, httplib::Response& res) {
    if (wants_html(req)) return page(path_id(req), res);
    send_json(res, 200, job_json(service.status(path_id(req))));
  });
  add("GET", "/v1/jobs/{id}/page", [&, page](const httplib::Request& req, httplib::Response& res) {
    page(path_id(req), res);
  });
  add("DELETE", "/v1/jobs/{id}", [&](const httplib::Request& req, httplib::Response& res) {
    JobRecord j = service.cancel(path_id(req));
    send_json(res, 202, job_json({j, std::nullopt}));
  });
  add("GET", "/v1/jobs/{id}/result", [&](const httplib::Request& req, httplib::Response& res) {
    send_json(res, 200, service.result(path_id(req)));
  });
  add("GET", "/v1/jobs/{id}/fsd.csv", [&](const httplib::Request& req, httplib::Response& res) {
    res.set_content(service.fsd_csv(path_id(req)), "text/csv");
  });
  add("GET", "/v1/jobs/{id}/mpf.csv", [&](const httplib::Request& req, httplib::Response& res) {
    res.set_content(service.mpf_csv(path_id(req)), "text/csv");
  });
  add("GET", "/v1/jobs/{id}/plot.svg", [&](const httplib::Request& req, httplib::Response& res) {
    res.set_content(service.plot_svg(path_id(req)), "image/svg+xml");
  });
  add("GET", "/v1/results", [&](const httplib::Request& req, httplib::Response& res) {
    send_json(res, 200, service.query_results(params_of(req)));
  });
  add("POST", "/v1/fits", [&](const httplib::Request& req, httplib::Response& res) {
    send_json(res, 200,
              service.fit(req.body, req.get_header_value("Content-Type"), params_of(req)));
  });
  return routes;
}

}  // namespace brisance::server
