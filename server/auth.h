#pragma once
// The service token: where it comes from (a file, the environment, the command line) and how a
// request proves it knows it. Bearer for API clients; Basic with the token as password so a
// browser can open the job page (it prompts once and then sends it on every request).
#include <optional>
#include <string>

#include "server/http/http_message.h"

namespace brisance::server {

/// True when `req` carries `Authorization: Bearer TOKEN` (scheme in any case) or
/// `Authorization: Basic base64(ANY_USER:TOKEN)`. Compares in time independent of where the
/// given value first differs.
bool has_token(const HttpRequest& req, const std::string& token);

/// The token in `path`: the file's content without trailing whitespace. Throws
/// std::runtime_error when the file cannot be read or holds no token.
std::string read_token_file(const std::string& path);

/// True when others than the owner may read `path` (the token file should be mode 0600).
bool readable_by_others(const std::string& path);

}  // namespace brisance::server
