// The entry point of one libFuzzer executable; POSESKETCH_FUZZ_TARGET names
// the target function (tests/fuzz/CMakeLists.txt builds one executable each).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return posesketch::fuzz::POSESKETCH_FUZZ_TARGET(data, size);
}
