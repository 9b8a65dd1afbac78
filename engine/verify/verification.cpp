#include "engine/api/verification.h"

#include <chrono>
#include <cmath>

#include "engine/verify/cases.h"

namespace brisance {

const std::vector<VerificationCase>& verification_cases() {
  // One explicit list, in the order of the README's table.
  static const std::vector<VerificationCase> cases = {
      {"stiffness_matrix", false, &verify::stiffness_matrix},
      {"cantilever", false, &verify::cantilever},
      {"wave_speed", false, &verify::wave_speed},
      {"rigid_rotation", false, &verify::rigid_rotation},
      {"energy_conservation", false, &verify::energy_conservation},
      {"bond_damping", false, &verify::bond_damping},
      {"stability_limit", false, &verify::stability_limit},
      {"determinism_threads", false, &verify::determinism_threads},
      {"restitution", false, &verify::restitution},
      {"fracture_threshold", false, &verify::fracture_threshold},
      {"fragments", false, &verify::fragments},
  };
  return cases;
}

std::vector<VerificationResult> run_verification(bool include_slow, const std::string& only) {
  std::vector<VerificationResult> out;
  for (const auto& c : verification_cases()) {
    if (!only.empty() && c.name != only) continue;
    if (only.empty() && c.slow && !include_slow) continue;
    const auto t0 = std::chrono::steady_clock::now();
    VerificationResult r;
    try {
      r = c.run();
    } catch (const std::exception& e) {
      r.name = c.name;
      r.passed = false;
      r.note = std::string("exception: ") + e.what();
    }
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.push_back(r);
  }
  return out;
}

nlohmann::json to_json(const VerificationResult& r) {
  auto finite = [](double v) -> nlohmann::json {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  return {{"name", r.name},         {"quantity", r.quantity},   {"measured", finite(r.measured)},
          {"reference", finite(r.reference)}, {"error", finite(r.error)},
          {"tolerance", r.tolerance}, {"passed", r.passed},     {"note", r.note},
          {"wall_s", r.wall_s}};
}

}  // namespace brisance
