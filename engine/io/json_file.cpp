#include "engine/io/json_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/common/error.h"
#include "engine/io/atomic_file.h"

namespace brisance {
namespace {

/// Line and column (1-based) of byte offset `byte` (nlohmann counts from 1 past the last read).
std::pair<std::size_t, std::size_t> line_column(const std::string& text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  const std::size_t end = std::min(byte == 0 ? 0 : byte - 1, text.size());
  for (std::size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

/// nlohmann's message without its "[json.exception.parse_error.101] parse error at ...: " prefix.
std::string parse_reason(const std::string& what) {
  std::size_t colon = what.find(": ");
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

std::string system_error_text(int err) { return std::strerror(err); }

}  // namespace

nlohmann::json parse_json_text(const std::string& text, const std::string& origin) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    auto [line, column] = line_column(text, e.byte);
    throw InputError(origin, "malformed JSON at line " + std::to_string(line) + ", column " +
                                 std::to_string(column) + ": " + parse_reason(e.what()));
  }
}

nlohmann::json read_json_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path.string(), "is a directory, not a JSON file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw InputError(path.string(), "cannot open: " + system_error_text(err));
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), "cannot read the file");
  return parse_json_text(buffer.str(), path.string());
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  AtomicFile f(path);
  f.write(content);
  f.commit();
}

void write_json_file_atomic(const std::filesystem::path& path, const nlohmann::json& value, int indent) {
  // Replace invalid UTF-8 (e.g. in a job name) rather than fail after a long run.
  write_file_atomic(path, value.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace brisance
