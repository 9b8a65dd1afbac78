#pragma once

namespace brisance {

/// `brisance plot DIR [--format svg|png|both] [--out PLOTDIR]`: the plots of a run's folder.
/// argv[0] is "plot". Returns 0; throws InputError (exit 2) for a folder without results.
int cmd_plot(int argc, char** argv);

}  // namespace brisance
