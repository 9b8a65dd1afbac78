#pragma once
// The plots of a run's folder (`brisance plot DIR`): the fragment size distribution from
// result.json, and the time series from history.csv (or the result's history when the CSV is
// gone): energy accounts and balance error, broken beams and fragments.
#include <filesystem>
#include <string>
#include <vector>

namespace brisance {

struct PlotRequest {
  std::filesystem::path run_dir;
  std::filesystem::path out_dir;  ///< empty: run_dir / "plots"
  bool svg = true, png = false;
};

/// Writes the plots the folder has data for and returns their paths. Throws InputError("DIR",
/// ...) when the folder holds neither result.json nor history.csv.
std::vector<std::filesystem::path> write_run_plots(const PlotRequest& request);

}  // namespace brisance
