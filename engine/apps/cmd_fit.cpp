// `brisance fit FILE.csv --kind sieve|fragments ...`: forwards to the analysis library, where
// the command is implemented and tested (engine/analysis/fit_cli.cpp).
#include "engine/apps/cmd_fit.h"

#include <iostream>
#include <string>
#include <vector>

#include "engine/analysis/fit_cli.h"

int cmd_fit(int argc, char** argv) {
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  return brisance::analysis::run_fit_command(args, std::cout, std::cerr);
}
