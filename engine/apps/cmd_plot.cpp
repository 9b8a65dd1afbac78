// `brisance plot DIR`: what a run's folder holds, as figures with titles, definitions and units.
#include "engine/apps/cmd_plot.h"

#include <cstdio>
#include <string>

#include "engine/apps/cli_args.h"
#include "engine/apps/run_plots.h"
#include "engine/common/error.h"

namespace brisance {
namespace {

constexpr const char* kPlotUsage =
    "usage: brisance plot DIR [--format svg|png|both] [--out PLOTDIR]\n"
    "\n"
    "Plots what the run folder DIR holds (made by brisance run --out DIR), into DIR/plots/:\n"
    "  fragment_size_distribution   n(s) on log-log axes with the fitted law, each of its terms\n"
    "                               and the region regressions; MPF(x) with the Swebrec fits\n"
    "                               (from DIR/result.json)\n"
    "  energy                       every energy account and the balance error against time\n"
    "  fracture                     broken beams, fragments and the largest fragment against time\n"
    "                               (both from DIR/history.csv, so a running job can be plotted)\n"
    "\n"
    "  --format F          svg (default), png (converted by rsvg-convert) or both\n"
    "  --out PLOTDIR       where the plots go (default DIR/plots)\n"
    "  --help, -h          this text\n"
    "\n"
    "Prints the files written. Exit 0 ok, 2 DIR holds no results or a bad option.\n";

}  // namespace

int cmd_plot(int argc, char** argv) {
  PlotRequest r;
  std::string dir, format = "svg";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string value;
    if (cli::is_help(arg)) {
      std::fputs(kPlotUsage, stdout);
      return 0;
    } else if (cli::option_value(argc, argv, i, "--format", value)) {
      format = value;
    } else if (cli::option_value(argc, argv, i, "--out", value)) {
      if (value.empty()) throw InputError("--out", "needs a directory name");
      r.out_dir = value;
    } else if (arg.size() > 1 && arg[0] == '-') {
      cli::unknown_option(arg, "plot");
    } else if (dir.empty()) {
      dir = arg;
    } else {
      throw InputError(arg, "a second folder; `brisance plot` takes one DIR");
    }
  }
  if (dir.empty()) throw InputError("DIR", "missing; usage: brisance plot DIR");
  if (format != "svg" && format != "png" && format != "both")
    throw InputError("--format", "\"" + format + "\" is not allowed; expected svg, png or both");
  r.run_dir = dir;
  r.svg = format != "png";
  r.png = format != "svg";
  for (const auto& path : write_run_plots(r)) std::printf("%s\n", path.c_str());
  return 0;
}

}  // namespace brisance
