#pragma once
#include <string>

namespace brisance {
/// The project version and the git commit the binary was configured from.
const char* version();
const char* git_commit();
}  // namespace brisance
