#pragma once

namespace brisance {

/// `brisance serve --db FILE [--host 127.0.0.1] [--port 8080] [--workers N] [--max-queue N]
/// [--token T] ...`. argv[0] is "serve". Runs until SIGTERM/SIGINT; returns the exit code.
/// Throws InputError (exit 2) for a bad option.
int cmd_serve(int argc, char** argv);

}  // namespace brisance
