#pragma once

namespace brisance {

/// `brisance verify [--json] [--slow] [--only NAME]`: the physics verification table.
/// argv[0] is "verify". Returns 0 when every case passed, 3 otherwise.
int cmd_verify(int argc, char** argv);

}  // namespace brisance
