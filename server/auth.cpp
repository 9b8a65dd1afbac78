#include "server/auth.h"

#include <sys/stat.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace brisance::server {

namespace {

// Constant time in the expected token's length, so timing does not reveal a matching prefix.
bool same_secret(const std::string& given, const std::string& expected) {
  std::size_t diff = given.size() ^ expected.size();
  for (std::size_t i = 0; i < expected.size(); ++i)
    diff |= static_cast<unsigned char>(expected[i] ^ (i < given.size() ? given[i] : '\0'));
  return diff == 0;
}

std::optional<std::string> base64_decode(const std::string& in) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  unsigned bits = 0;
  int nbits = 0;
  std::size_t i = 0;
  for (; i < in.size() && in[i] != '='; ++i) {
    const int v = value(in[i]);
    if (v < 0) return std::nullopt;
    bits = (bits << 6) | static_cast<unsigned>(v);
    nbits += 6;
    if (nbits >= 8) {
      nbits -= 8;
      out += static_cast<char>((bits >> nbits) & 0xff);
    }
  }
  for (; i < in.size(); ++i)
    if (in[i] != '=') return std::nullopt;
  return out;
}

}  // namespace

bool has_token(const HttpRequest& req, const std::string& token) {
  const std::string auth = req.header("Authorization");
  const auto space = auth.find(' ');
  if (space == std::string::npos) return false;
  const std::string scheme = auth.substr(0, space);
  const auto start = auth.find_first_not_of(' ', space);
  std::string rest = start == std::string::npos ? std::string() : auth.substr(start);
  while (!rest.empty() && rest.back() == ' ') rest.pop_back();
  if (iequals(scheme, "Bearer")) return same_secret(rest, token);
  if (iequals(scheme, "Basic")) {
    auto decoded = base64_decode(rest);
    if (!decoded) return false;
    const auto colon = decoded->find(':');
    if (colon == std::string::npos) return false;
    return same_secret(decoded->substr(colon + 1), token);
  }
  return false;
}

std::string read_token_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read the token file " + path);
  std::stringstream text;
  text << in.rdbuf();
  std::string token = text.str();
  while (!token.empty() && (token.back() == '\n' || token.back() == '\r' || token.back() == ' ' ||
                            token.back() == '\t'))
    token.pop_back();
  if (token.empty()) throw std::runtime_error("the token file " + path + " is empty");
  for (unsigned char c : token)
    if (c < 0x21 || c > 0x7e)
      throw std::runtime_error("the token in " + path +
                               " must be one line of visible ASCII characters");
  return token;
}

bool readable_by_others(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  return (st.st_mode & (S_IRGRP | S_IROTH)) != 0;
}

}  // namespace brisance::server
