#pragma once
// The physics verification cases (`brisance verify`, and ctest): each measures one physical
// claim of the kernel against an analytic or published reference.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace brisance {

struct VerificationResult {
  std::string name;       ///< e.g. "cantilever"
  std::string quantity;   ///< what was measured, with its unit, e.g. "tip deflection / (PL³/3EI)"
  double measured = 0;
  double reference = 0;
  double error = 0;       ///< as defined by the case (relative unless `note` says otherwise)
  double tolerance = 0;
  bool passed = false;
  std::string note;       ///< method, formula, or why it failed
  double wall_s = 0;
};

struct VerificationCase {
  std::string name;
  bool slow = false;  ///< only with `brisance verify --slow`
  VerificationResult (*run)();
};

/// Every registered case, in table order.
const std::vector<VerificationCase>& verification_cases();
/// Runs the fast cases (and the slow ones when `include_slow`), or only `only` when non-empty.
std::vector<VerificationResult> run_verification(bool include_slow, const std::string& only = {});
nlohmann::json to_json(const VerificationResult& r);

}  // namespace brisance
