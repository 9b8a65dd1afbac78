#pragma once
// Range checks shared by the load constructors: a failed check names the load field (as a
// JSON pointer under /load), its value and the allowed range.
#include <sstream>
#include <string>

#include "engine/common/error.h"

namespace brisance::load_checks {

inline std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

inline void require(bool ok, const char* field, double value, const std::string& range) {
  if (!ok)
    throw InputError(
        std::string("/load/") + field,
        std::string("load.") + field + " = " + num(value) + " is out of range; allowed " + range);
}

}  // namespace brisance::load_checks
