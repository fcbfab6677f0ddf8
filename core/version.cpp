#include "version.h"
namespace posesketch {
const char* version() { return "0.1.0"; }
}  // namespace posesketch
