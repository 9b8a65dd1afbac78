#pragma once
// Method + path routing over raw paths. A path is split at '/' before decoding, so an encoded
// "%2F" stays inside its segment and never acts as a separator. A path that exists under other
// methods answers 405 with Allow; HEAD is served by the GET route.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "server/http/http_message.h"

namespace brisance::server {

/// One registered route, in OpenAPI path form ("/v1/jobs/{id}").
struct RouteSpec {
  std::string method;
  std::string path;
};

class Router {
 public:
  using Handler = std::function<void(const HttpRequest&, HttpResponse&)>;

  /// `path` is literal segments and "{id}" placeholders (a decimal job id).
  void add(std::string method, std::string path, Handler handler);

  struct Match {
    enum class Kind { found, no_path, no_method } kind = Kind::no_path;
    const Handler* handler = nullptr;
    std::vector<std::string> params;  ///< decoded placeholder values, in path order
    std::string allow;                ///< for no_method: "GET, DELETE"
  };
  Match match(std::string_view method, std::string_view raw_path) const;

  const std::vector<RouteSpec>& routes() const { return specs_; }

 private:
  struct Route {
    std::string method;
    std::vector<std::string> segments;  ///< "{id}" marks a placeholder
    Handler handler;
  };
  std::vector<Route> routes_;
  std::vector<RouteSpec> specs_;
};

}  // namespace brisance::server
