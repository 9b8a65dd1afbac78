#include "engine/common/version.h"

namespace brisance {
const char* version() { return BRISANCE_VERSION; }
const char* git_commit() { return BRISANCE_GIT_COMMIT; }
const char* compiler() { return BRISANCE_COMPILER; }
const char* build_type() { return BRISANCE_BUILD_TYPE; }
const char* compile_flags() { return BRISANCE_CXX_FLAGS; }
}  // namespace brisance
