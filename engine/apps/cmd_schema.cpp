// `brisance schema`: the schemas the binary validates with, and the job reference made from them.
#include "engine/apps/cmd_schema.h"

#include <cstdio>
#include <string>

#include "engine/apps/cli_args.h"
#include "engine/common/error.h"
#include "engine/io/embedded_schemas.h"
#include "engine/io/job_reference.h"

namespace brisance {
namespace {

constexpr const char* kSchemaUsage =
    "usage: brisance schema [job|result] [--markdown]\n"
    "\n"
    "Prints the JSON Schema (draft-07) this binary validates jobs (default) or results with.\n"
    "  --markdown          the job reference instead: every field with its default, what it\n"
    "                      allows, when it applies and what it means (docs/job_reference.md)\n"
    "  --help, -h          this text\n";

}  // namespace

int cmd_schema(int argc, char** argv) {
  std::string which = "job";
  bool markdown = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (cli::is_help(arg)) {
      std::fputs(kSchemaUsage, stdout);
      return 0;
    } else if (arg == "--markdown") {
      markdown = true;
    } else if (arg == "job" || arg == "result") {
      which = arg;
    } else if (arg.size() > 1 && arg[0] == '-') {
      cli::unknown_option(arg, "schema");
    } else {
      throw InputError(arg, "unknown schema; allowed job, result");
    }
  }
  if (markdown && which != "job") throw InputError("--markdown", "the reference is made for the job schema only");
  if (markdown) std::fputs(job_reference_markdown().c_str(), stdout);
  else std::fputs(which == "job" ? embedded::job_schema_json : embedded::result_schema_json, stdout);
  return 0;
}

}  // namespace brisance
