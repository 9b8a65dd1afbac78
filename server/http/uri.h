#pragma once
// Decoding of request paths and query strings: strict percent-decoding, UTF-8 checking, and
// the query split into (key, value) pairs at the first '=' of each pair.
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace brisance::server {

/// Well-formed UTF-8 (no overlong forms, no surrogates, nothing above U+10FFFF).
bool is_valid_utf8(std::string_view s);

/// Decodes %XX escapes (and '+' as a space when `plus_is_space`, as in query strings).
/// nullopt when an escape is malformed, or the result is not valid UTF-8 or holds a NUL.
std::optional<std::string> percent_decode(std::string_view s, bool plus_is_space);

using QueryParams = std::multimap<std::string, std::string>;

/// The pairs of a raw query string, each split at its first '=' (so "scene=a=b" keeps "a=b").
/// Throws std::invalid_argument naming the pair that does not decode.
QueryParams parse_query(std::string_view raw_query);

}  // namespace brisance::server
