#pragma once
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

namespace brisance::analysis::testing {

/// JSON pointer of the first NaN/inf number, or "" when all numbers are finite.
inline std::string first_non_finite(const nlohmann::json& j, const std::string& at = "") {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) return at.empty() ? "/" : at;
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) {
      auto r = first_non_finite(it.value(), at + "/" + it.key());
      if (!r.empty()) return r;
    }
  if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i) {
      auto r = first_non_finite(j[i], at + "/" + std::to_string(i));
      if (!r.empty()) return r;
    }
  return "";
}

}  // namespace brisance::analysis::testing
