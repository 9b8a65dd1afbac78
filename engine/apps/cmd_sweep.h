#pragma once

namespace brisance {

/// `brisance sweep JOB.json --set key=v1,v2,... [--set ...] [--out DIR]`: runs the grid, one
/// folder per point, a summary CSV; resumable. argv[0] is "sweep". Returns 0 when every point
/// succeeded, 3 when one failed, 4 when interrupted; throws InputError (exit 2) for a bad job,
/// value or option before anything runs.
int cmd_sweep(int argc, char** argv);

}  // namespace brisance
