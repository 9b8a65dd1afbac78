#pragma once

namespace brisance {

/// `brisance pack JOB.json --out FILE [--set key.path=value ...] [--threads N]`: builds the
/// job's scene once and writes it as a brisance packing file, for scene.packing_file. argv[0]
/// is "pack". Returns 0; throws InputError (exit 2) for a bad job, option or output path.
int cmd_pack(int argc, char** argv);

}  // namespace brisance
