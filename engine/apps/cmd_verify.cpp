// `brisance verify`: runs the physics verification cases and prints the table (or JSON).
#include "engine/apps/cmd_verify.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/api/verification.h"
#include "engine/apps/cli_args.h"
#include "engine/common/error.h"

namespace brisance {
namespace {

constexpr const char* kVerifyUsage =
    "usage: brisance verify [--json] [--slow] [--only NAME]\n"
    "\n"
    "Runs the physics verification cases: each measures one claim of the kernel against an\n"
    "analytic or published reference and passes when the error is within its tolerance.\n"
    "\n"
    "  --json          print the results as JSON instead of a table\n"
    "  --slow          include the slow cases\n"
    "  --only NAME     run only the case NAME (slow or not)\n"
    "  --list          list the cases and exit\n"
    "  --help, -h      this text\n"
    "\n"
    "Exit 0 when every case passed, 3 when any failed, 2 for a bad option.\n";

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// Display width of UTF-8 text (code points; the quantities use ³, −, µ).
std::size_t display_width(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s)
    if ((c & 0xC0) != 0x80) ++n;
  return n;
}

void print_table(const std::vector<VerificationResult>& results) {
  const std::vector<std::string> header = {"case", "quantity", "measured", "reference", "error", "tolerance", "result", "note"};
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : results)
    rows.push_back({r.name, r.quantity, number(r.measured), number(r.reference), number(r.error), number(r.tolerance),
                    r.passed ? "PASS" : "FAIL", r.note});
  std::vector<std::size_t> width(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) {
    width[c] = header[c].size();
    for (const auto& row : rows) width[c] = std::max(width[c], display_width(row[c]));
  }
  auto print_row = [&](const std::vector<std::string>& row) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      std::string cell = row[c];
      // The note column is last; no padding needed.
      if (c + 1 < row.size()) cell.append(width[c] - std::min(width[c], display_width(cell)), ' ');
      line += (c ? "  " : "") + cell;
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    std::printf("%s\n", line.c_str());
  };
  print_row(header);
  std::vector<std::string> rule;
  for (std::size_t c = 0; c < header.size(); ++c) rule.push_back(std::string(c + 1 < header.size() ? width[c] : 4, '-'));
  print_row(rule);
  for (const auto& row : rows) print_row(row);
}

}  // namespace

int cmd_verify(int argc, char** argv) {
  bool as_json = false, slow = false, list = false;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string value;
    if (cli::is_help(arg)) {
      std::fputs(kVerifyUsage, stdout);
      return 0;
    } else if (arg == "--json") {
      as_json = true;
    } else if (arg == "--slow") {
      slow = true;
    } else if (arg == "--list") {
      list = true;
    } else if (cli::option_value(argc, argv, i, "--only", value)) {
      only = value;
    } else {
      cli::unknown_option(arg, "verify");
    }
  }

  const auto& cases = verification_cases();
  if (list) {
    for (const auto& c : cases) std::printf("%s%s\n", c.name.c_str(), c.slow ? "  (slow)" : "");
    return 0;
  }
  if (!only.empty() &&
      std::none_of(cases.begin(), cases.end(), [&](const VerificationCase& c) { return c.name == only; })) {
    std::string names;
    for (const auto& c : cases) names += (names.empty() ? "" : ", ") + c.name;
    throw InputError("--only", "no verification case \"" + only + "\"; cases: " + (names.empty() ? "(none)" : names));
  }

  const std::vector<VerificationResult> results = run_verification(slow, only);
  const bool all_passed =
      !results.empty() && std::all_of(results.begin(), results.end(), [](const VerificationResult& r) { return r.passed; });

  if (as_json) {
    nlohmann::json doc = {{"passed", all_passed}, {"cases", nlohmann::json::array()}};
    for (const auto& r : results) doc["cases"].push_back(to_json(r));
    std::printf("%s\n", doc.dump(2).c_str());
  } else {
    print_table(results);
    const auto n_passed = std::count_if(results.begin(), results.end(), [](const VerificationResult& r) { return r.passed; });
    std::printf("\n%lld of %zu cases passed%s\n", static_cast<long long>(n_passed), results.size(),
                results.empty() ? " (no case ran)" : "");
  }
  return all_passed ? 0 : 3;
}

}  // namespace brisance
