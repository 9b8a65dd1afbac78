#pragma once

namespace brisance {

/// `brisance schema [job|result] [--markdown]`: prints a schema, or the job reference generated
/// from it. argv[0] is "schema". Returns 0; throws InputError (exit 2) for a bad argument.
int cmd_schema(int argc, char** argv);

}  // namespace brisance
