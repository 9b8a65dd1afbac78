#pragma once
// A run's time series, like LAMMPS's thermo output: one row every run.history_every_us (and at
// the last step), with every energy account, the balance error, broken beams and fragments.
// Kept in memory for the result (column-major, "history" in result.json) and appended to
// DIR/history.csv as the run goes, so a long run can be watched and a crash loses nothing
// before the last row.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/kernel/simulation.h"

namespace brisance {

class History {
 public:
  /// replica, step, t_us, the EnergyAccount fields (J; balance_error dimensionless), broken_beams,
  /// intact_beams, fragments, largest_fragment (particles), contact_candidates, wall_s.
  static const std::vector<std::string>& columns();

  /// One row at the Simulation's current step (walks the beams twice: energy and fragments).
  /// `whole_model`: false for a rank's part of a split run, whose beam and fragment counts
  /// would be partial: those columns are then NaN (null in the result). Every rank of a split
  /// run calls it at the same steps (energy() adds up over the ranks).
  static std::vector<double> row(Simulation& sim, int replica, double wall_s, bool whole_model = true);

  void add(std::vector<double> row) { rows_.push_back(std::move(row)); }
  const std::vector<std::vector<double>>& rows() const { return rows_; }
  /// {"t_us": [...], "step": [...], ...}: one array per column.
  nlohmann::json to_json() const;
  /// Rows as a checkpoint keeps them ([[...], ...]; exact doubles in CBOR).
  nlohmann::json rows_json() const;
  static History from_rows_json(const nlohmann::json& rows);

  static std::string csv_header();
  /// Shortest text that reads back to the same doubles.
  static std::string csv_line(const std::vector<double>& row);

 private:
  std::vector<std::vector<double>> rows_;
};

/// DIR/history.csv: rewritten with the rows so far when opened (a resumed run drops the rows
/// written after its checkpoint), then appended one flushed line per row.
class HistoryFile {
 public:
  HistoryFile(const std::filesystem::path& path, const History& so_far);
  void append(const std::vector<double>& row);
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

}  // namespace brisance
