#pragma once

namespace brisance {

/// `brisance resume DIR [--threads N] [--quiet]`: continues the run whose checkpoint is
/// DIR/checkpoint.bin. argv[0] is "resume". Returns the exit code (0 ok, 3 run failed,
/// 4 interrupted again); throws InputError (exit 2) when there is no usable checkpoint, before
/// anything is written.
int cmd_resume(int argc, char** argv);

}  // namespace brisance
