#include "engine/common/version.h"

namespace brisance {
const char* version() { return BRISANCE_VERSION; }
const char* git_commit() { return BRISANCE_GIT_COMMIT; }
}  // namespace brisance
