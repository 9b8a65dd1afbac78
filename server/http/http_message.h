#pragma once
// A request as the routes see it (already framed, size-checked and complete) and the answer
// they fill in. Independent of the transport, so routes and tests need no network library.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace brisance::server {

/// ASCII case-insensitive equality, for header names and auth schemes.
inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

/// The media type of a Content-Type value, lower case, without parameters:
/// "Application/JSON; charset=utf-8" → "application/json".
inline std::string media_type(std::string_view content_type) {
  std::string t(content_type.substr(0, content_type.find(';')));
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.pop_back();
  std::size_t start = t.find_first_not_of(" \t");
  t = start == std::string::npos ? std::string() : t.substr(start);
  for (auto& c : t)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return t;
}

using HeaderList = std::vector<std::pair<std::string, std::string>>;

struct HttpRequest {
  std::string method;  ///< "GET", "POST", ... as sent (HEAD arrives as HEAD)
  std::string target;  ///< the raw request target: path and query, not decoded
  std::string path;    ///< the raw path (target up to '?'), not decoded
  std::string query;   ///< the raw query (after '?'), not decoded; empty when absent
  HeaderList headers;
  std::string body;
  std::vector<std::string> path_params;  ///< decoded "{id}" captures of the matched route
  std::string remote;                    ///< peer address, for logs

  bool has_header(std::string_view name) const {
    for (const auto& [k, v] : headers)
      if (iequals(k, name)) return true;
    return false;
  }
  /// The first value of `name`, or "" when absent.
  std::string header(std::string_view name) const {
    for (const auto& [k, v] : headers)
      if (iequals(k, name)) return v;
    return {};
  }
  std::size_t header_count(std::string_view name) const {
    std::size_t n = 0;
    for (const auto& [k, v] : headers) n += iequals(k, name);
    return n;
  }
};

struct HttpResponse {
  int status = 200;
  HeaderList headers;
  std::string body;
  std::string content_type;

  void set_content(std::string b, std::string type) {
    body = std::move(b);
    content_type = std::move(type);
  }
  /// Replaces an existing header of the same name.
  void set_header(std::string name, std::string value) {
    for (auto& [k, v] : headers)
      if (iequals(k, name)) {
        v = std::move(value);
        return;
      }
    headers.emplace_back(std::move(name), std::move(value));
  }
  std::string header(std::string_view name) const {
    for (const auto& [k, v] : headers)
      if (iequals(k, name)) return v;
    return {};
  }
};

}  // namespace brisance::server
