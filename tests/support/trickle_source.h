// A source that hands out at most `step` bytes a call, so that a reader's
// every token, line and block crosses a short read somewhere.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string_view>

#include "base/byte_source.h"

namespace posesketch::testing {

class TrickleSource final : public ByteSource {
public:
    TrickleSource(std::string_view data, std::size_t step) : data_(data), step_(step) {}
    std::size_t read(char* buf, std::size_t n) override { return data_.read(buf, std::min(n, step_)); }

private:
    MemorySource data_;
    std::size_t step_;
};

}  // namespace posesketch::testing
