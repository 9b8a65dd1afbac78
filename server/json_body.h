#pragma once
// Request bodies as strict JSON: one document, valid UTF-8, no key twice in an object, bounded
// nesting, every number within the range of a double. Anything else is a 400 that says where
// and why, never a library message or a 500.
#include <string>

#include <nlohmann/json.hpp>

namespace brisance::server {

constexpr int kMaxJsonDepth = 64;

/// Throws ApiError(400, "malformed_json") naming the byte offset and the problem.
nlohmann::json parse_json_body(const std::string& body, int max_depth = kMaxJsonDepth);

/// A response body: invalid UTF-8 in strings (e.g. echoed input) is replaced, never thrown.
std::string dump_json(const nlohmann::json& doc);

}  // namespace brisance::server
