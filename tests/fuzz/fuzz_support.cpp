#include <cstdio>
#include <cstdlib>

#include "fuzz_targets.h"

namespace posesketch::fuzz {

void abort_if_long(const std::string& message) {
    // The longest fixed texts (the list of joint names) are about 300 bytes;
    // each excerpt of the input adds at most 43.
    constexpr std::size_t kMostBytes = 600;
    if (message.size() <= kMostBytes) return;
    std::fprintf(stderr, "message of %zu bytes: %.200s...\n", message.size(), message.c_str());
    std::abort();
}

}  // namespace posesketch::fuzz
