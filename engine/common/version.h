#pragma once
#include <string>

namespace brisance {
/// The project version and the git commit the binary was configured from.
const char* version();
const char* git_commit();
/// The compiler (id and version), build type and C++ flags the binary was built with.
const char* compiler();
const char* build_type();
const char* compile_flags();
}  // namespace brisance
