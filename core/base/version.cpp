#include "base/version.h"

#include "project_version.h"

namespace posesketch {
const char* version() { return POSESKETCH_PROJECT_VERSION; }
}  // namespace posesketch
