#pragma once
// JSON numbers that can never be NaN or infinite: a non-finite value becomes null.
#include <cmath>

#include <nlohmann/json.hpp>

namespace brisance::analysis {

inline nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace brisance::analysis
