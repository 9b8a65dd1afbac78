#pragma once
// Writes a plot made as SVG text to a file: as is for .svg; .png through rsvg-convert (Debian
// package librsvg2-bin), started with an argument vector (posix_spawn, no shell), so any file
// name — quotes, blanks, "$(...)" — is only ever a file name.
#include <filesystem>
#include <string>

namespace brisance::analysis {

/// `path` ends in .svg or .png. Throws InputError(option, ...) when the file cannot be written,
/// the extension is neither, or the PNG converter is missing or fails (the SVG is then kept
/// beside the requested file, as `path` + ".svg", and the message says so).
void write_plot(const std::filesystem::path& path, const std::string& svg, const std::string& option);

}  // namespace brisance::analysis
