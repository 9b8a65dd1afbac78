#pragma once
// Reading JSON files with errors a user can act on, and writing files so that a crash never
// leaves a half-written one behind.
#include <filesystem>
#include <string_view>

#include <nlohmann/json.hpp>

namespace brisance {

/// Reads and parses `path`. Throws InputError(path, ...) when the file is missing, unreadable
/// or a directory, and when it is not valid JSON (the message gives line and column).
nlohmann::json read_json_file(const std::filesystem::path& path);

/// Parses `text` (from `origin`, used in messages) as JSON; InputError(origin, ...) with line
/// and column when malformed.
nlohmann::json parse_json_text(const std::string& text, const std::string& origin);

/// Writes `content` to `path` atomically: a temporary file in the same directory is written,
/// fsync'ed and renamed over `path`, and the directory is fsync'ed. Readers see the old file
/// or the new one, never a part. Creates missing parent directories. Throws InputError(path,
/// ...) naming the system error when it cannot.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// write_file_atomic of `value.dump(indent)` plus a final newline.
void write_json_file_atomic(const std::filesystem::path& path, const nlohmann::json& value,
                            int indent = 2);

}  // namespace brisance
