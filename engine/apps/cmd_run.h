#pragma once

namespace brisance {

/// `brisance run JOB.json [--out DIR] [--threads N] [--set key.path=value ...] [--quiet]`.
/// argv[0] is "run". Returns the exit code (0 ok, 3 run failed); throws InputError (exit 2)
/// for a bad job or option, before anything is written.
int cmd_run(int argc, char** argv);

}  // namespace brisance
