// SHA-256 (FIPS 180-4), used to recognise a clip already imported by its content.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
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
// is hashed in the same single pass that parses it. Past its first
// kHashedInline bytes, a source's bytes are hashed on a thread of its own,
// from copies of what read() passed on: on a large clip hashing is a tenth of
// the parsing thread's work (SHA-256 runs at about 1.7 GB/s, the parse at a
// fifth of that), and the copy a fiftieth. Small files, most of a corpus,
// never start the thread.
class HashingSource final : public ByteSource {
public:
    static constexpr std::uint64_t kHashedInline = 4u << 20;

    explicit HashingSource(ByteSource& inner);
    ~HashingSource() override;
    HashingSource(const HashingSource&) = delete;
    HashingSource& operator=(const HashingSource&) = delete;
    std::size_t read(char* buf, std::size_t n) override;
    // Of every byte read so far; waits for the thread.
    std::string hex_digest();
    std::uint64_t bytes() const { return bytes_; }

private:
    class Worker;

    ByteSource& inner_;
    Sha256 sha_;  // the worker's while it runs
    std::uint64_t bytes_ = 0;
    std::unique_ptr<Worker> worker_;
};

}  // namespace posesketch
