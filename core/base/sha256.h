// SHA-256 (FIPS 180-4), used to recognise a clip already imported by its content.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "base/byte_source.h"

namespace posesketch {

class Sha256 {
public:
    Sha256();
    void update(const void* data, std::size_t n);
    std::array<std::uint8_t, 32> finish();
    // Lower-case hex of finish().
    std::string hex_digest();
    // Bytes hashed so far.
    std::uint64_t bytes() const { return total_; }

private:
    std::uint32_t h_[8];
    std::uint8_t buf_[64];
    std::size_t buf_len_ = 0;
    std::uint64_t total_ = 0;
};

// "sha-ni" when the x86 SHA instructions are used, else "portable". Setting
// POSESKETCH_SHA256_PORTABLE in the environment forces the portable code.
const char* sha256_implementation();

// Passes bytes through from another source while hashing them, so that a file
// is hashed in the same single pass that parses it.
class HashingSource final : public ByteSource {
public:
    explicit HashingSource(ByteSource& inner) : inner_(inner) {}
    std::size_t read(char* buf, std::size_t n) override;
    std::string hex_digest() { return sha_.hex_digest(); }
    std::uint64_t bytes() const { return sha_.bytes(); }

private:
    ByteSource& inner_;
    Sha256 sha_;
};

}  // namespace posesketch
