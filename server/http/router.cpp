#include "server/http/router.h"

#include <algorithm>
#include <optional>

#include "server/http/uri.h"

namespace brisance::server {

namespace {

std::vector<std::string_view> split_path(std::string_view path) {
  std::vector<std::string_view> out;
  if (path.empty() || path.front() != '/') return out;
  path.remove_prefix(1);
  for (;;) {
    const auto slash = path.find('/');
    out.push_back(path.substr(0, slash));
    if (slash == std::string_view::npos) break;
    path.remove_prefix(slash + 1);
  }
  return out;
}

bool is_id(const std::string& s) {
  return !s.empty() && s.size() <= 18 &&
         std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

void Router::add(std::string method, std::string path, Handler handler) {
  Route r;
  r.method = method;
  for (auto seg : split_path(path)) r.segments.emplace_back(seg);
  r.handler = std::move(handler);
  routes_.push_back(std::move(r));
  specs_.push_back({std::move(method), std::move(path)});
}

Router::Match Router::match(std::string_view method, std::string_view raw_path) const {
  Match m;
  const auto raw = split_path(raw_path);
  std::vector<std::optional<std::string>> decoded;
  decoded.reserve(raw.size());
  for (auto seg : raw) decoded.push_back(percent_decode(seg, false));
  const std::string_view want = method == "HEAD" ? std::string_view("GET") : method;
  std::vector<std::string> allowed;
  for (const Route& r : routes_) {
    if (r.segments.size() != decoded.size()) continue;
    std::vector<std::string> params;
    bool ok = true;
    for (std::size_t i = 0; i < decoded.size() && ok; ++i) {
      if (!decoded[i]) ok = false;
      else if (r.segments[i] == "{id}") {
        ok = is_id(*decoded[i]);
        if (ok) params.push_back(*decoded[i]);
      } else {
        ok = r.segments[i] == *decoded[i];
      }
    }
    if (!ok) continue;
    if (r.method == want) {
      m.kind = Match::Kind::found;
      m.handler = &r.handler;
      m.params = std::move(params);
      return m;
    }
    if (std::find(allowed.begin(), allowed.end(), r.method) == allowed.end())
      allowed.push_back(r.method);
  }
  if (!allowed.empty()) {
    m.kind = Match::Kind::no_method;
    if (std::find(allowed.begin(), allowed.end(), "GET") != allowed.end()) allowed.push_back("HEAD");
    for (std::size_t i = 0; i < allowed.size(); ++i) m.allow += (i ? ", " : "") + allowed[i];
  }
  return m;
}

}  // namespace brisance::server
