#pragma once
// Sieving data: the CSV reader and the Paper IV Appendix A transform MPF(x) → n(s).
#include <optional>
#include <string>
#include <vector>

#include "engine/analysis/ns_data.h"

namespace brisance::analysis {

struct SieveRow {
  double mesh_mm = 0;
  double mpf_percent = 0;
  int line = 0;  ///< 1-based line in the file, for messages
};

/// Parses `mesh_mm,mpf_percent` (an optional header line naming exactly these columns; blank
/// lines and lines starting with '#' are skipped; CRLF accepted). Validates: ≥ 2 rows, finite
/// non-negative numbers, meshes > 0 and strictly ascending, MPF ≤ 100 %.
/// Throws InputError("row N/field", ...) naming the first offending row. An MPF that decreases
/// with mesh size is not refused here (a transcription error in a row the fits never use must
/// not stop the analysis): sieve_to_ns marks the bins next to it as suspect.
std::vector<SieveRow> parse_sieve_csv(const std::string& text);

/// Removes the rows whose mesh equals one of `meshes_mm` (relative tolerance 1e-9) and returns
/// the removed rows in `dropped`. Throws InputError("drop_row", ...) for a mesh not in the table
/// (naming the nearest mesh) or when fewer than 2 rows would remain.
std::vector<SieveRow> drop_rows(const std::vector<SieveRow>& rows,
                                const std::vector<double>& meshes_mm,
                                std::vector<SieveRow>& dropped);

/// Appendix A with the conventions of data/README.md: MPF in percent, prefactor C = 1,
/// s = (x/x_min)³, n = x_min³ MPF'(x) / (3 x² s); the first bin [0, x_min] is plotted at x_min/2
/// (s = 1/8), the others at the geometric mid-point of the bin; bins with ΔMPF ≤ 0 are dropped.
/// `x_min_mm` overrides the smallest mesh: meshes below it are dropped. A pair of rows whose MPF
/// decreases goes into NsData::suspect_rows, and every bin touching either row gets `suspect`.
NsData sieve_to_ns(const std::vector<SieveRow>& rows, std::optional<double> x_min_mm);

}  // namespace brisance::analysis
