#pragma once
// Small helpers for sub-command option parsing: `--name VALUE` and `--name=VALUE`, numbers
// with range checks. Problems are InputError(option, message), i.e. exit code 2.
#include <cerrno>
#include <cstdlib>
#include <string>
#include <string_view>

#include "engine/common/error.h"

namespace brisance::cli {

/// When argv[i] is `name VALUE` or `name=VALUE`, stores VALUE in `value`, leaves `i` on the
/// last argument consumed and returns true. Throws when `name` is last and has no value.
inline bool option_value(int argc, char** argv, int& i, std::string_view name, std::string& value) {
  std::string_view arg = argv[i];
  if (arg == name) {
    if (i + 1 >= argc) throw InputError(std::string(name), "needs a value");
    value = argv[++i];
    return true;
  }
  if (arg.size() > name.size() && arg.substr(0, name.size()) == name && arg[name.size()] == '=') {
    value = std::string(arg.substr(name.size() + 1));
    return true;
  }
  return false;
}

inline bool is_help(std::string_view arg) { return arg == "--help" || arg == "-h"; }

/// Parses an integer option value in [lo, hi].
inline long parse_int(std::string_view option, const std::string& text, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi)
    throw InputError(std::string(option), "\"" + text + "\" is not allowed; expected an integer from " +
                                              std::to_string(lo) + " to " + std::to_string(hi));
  return v;
}

/// Parses an "on" / "off" option value.
inline bool parse_on_off(std::string_view option, const std::string& text) {
  if (text == "on") return true;
  if (text == "off") return false;
  throw InputError(std::string(option), "\"" + text + "\" is not allowed; expected on or off");
}

[[noreturn]] inline void unknown_option(std::string_view arg, std::string_view command) {
  throw InputError(std::string(arg), "unknown option; see `brisance " + std::string(command) + " --help`");
}

}  // namespace brisance::cli
