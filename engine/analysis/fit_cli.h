#pragma once
// `brisance fit`: the command-line front of the analysis (DESIGN §7). Lives in the analysis
// library so it can be tested without the main binary; engine/apps/cmd_fit.cpp forwards to it.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace brisance::analysis {

/// args excludes the sub-command name. Returns the exit code: 0 ok, 2 bad input (message on
/// `err` naming the row/field/option).
int run_fit_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// Reads a fragment list CSV `particles,volume_m3` (one fragment per row; header required).
/// Throws InputError("row N/field", ...).
void parse_fragment_csv(const std::string& text, std::vector<std::uint64_t>& particles,
                        std::vector<double>& volume_m3);

extern const char* const kFitHelp;

}  // namespace brisance::analysis
