// libFuzzer target for the sieve CSV reader and everything behind it (Appendix A transform,
// automatic regions, law fits). Any input must either throw InputError or give a JSON with
// only finite numbers. Not part of the default build; see tests/fuzz/README.md.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "engine/analysis/fit_api.h"
#include "engine/common/error.h"

namespace {
bool all_finite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured())
    for (const auto& e : j)
      if (!all_finite(e)) return false;
  return true;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;  // keep each run short; the fits are O(points)
  const std::string text(reinterpret_cast<const char*>(data), size);
  brisance::analysis::FitOptions o;
  try {
    const auto j = brisance::analysis::fit_sieve_text(text, o);
    if (!all_finite(j)) std::abort();
  } catch (const brisance::InputError&) {
  }
  return 0;
}
