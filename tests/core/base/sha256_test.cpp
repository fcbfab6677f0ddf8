#include "base/sha256.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "test_data.h"
#include "trickle_source.h"

namespace posesketch {
namespace {

std::string sha256_hex(const std::string& message) {
    Sha256 sha;
    sha.update(message.data(), message.size());
    return sha.hex_digest();
}

// Digests from the FIPS 180-4 examples (NIST CSRC "SHA256.pdf") and the
// long-message vector of the NIST test suite.
TEST(Sha256, EmptyMessage) {
    EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, Abc) {
    EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, TwoBlockMessage448Bits) {
    EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, OneMillionA) {
    EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, OneMillionAFedInUnevenPieces) {
    // Pieces of 1..97 bytes cross the 64-byte block boundary at every offset.
    std::string a(1000000, 'a');
    Sha256 sha;
    std::size_t pos = 0;
    for (std::size_t piece = 1; pos < a.size(); piece = piece % 97 + 1) {
        std::size_t n = std::min(piece, a.size() - pos);
        sha.update(a.data() + pos, n);
        pos += n;
    }
    EXPECT_EQ(sha.hex_digest(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PaddingBoundaries) {
    // Lengths 55, 56 and 64 sit on the edges where the length field does or
    // does not fit in the last block. Each is checked against the digest of the
    // same bytes fed one at a time, and against each other for distinctness.
    for (std::size_t len : {55u, 56u, 57u, 63u, 64u, 65u, 119u, 120u}) {
        std::string m(len, 'x');
        Sha256 bytewise;
        for (char c : m) bytewise.update(&c, 1);
        EXPECT_EQ(sha256_hex(m), bytewise.hex_digest()) << len;
    }
    EXPECT_NE(sha256_hex(std::string(55, 'x')), sha256_hex(std::string(56, 'x')));
}

TEST(Sha256, DigestCanBeReadTwiceAndHashingGoesOn) {
    Sha256 sha;
    sha.update("ab", 2);
    std::string first = sha.hex_digest();
    EXPECT_EQ(first, sha.hex_digest());
    EXPECT_EQ(first, sha256_hex("ab"));
    sha.update("c", 1);
    EXPECT_EQ(sha.hex_digest(), sha256_hex("abc"));
}

// An empty chunk (a null pointer with no bytes, as an empty vector's data()
// gives) adds nothing, even in the middle of a block: the sanitized build
// caught a memcpy from null here.
TEST(Sha256, NullEmptyChunkAddsNothing) {
    Sha256 sha;
    sha.update("ab", 2);
    sha.update(nullptr, 0);
    sha.update("c", 1);
    EXPECT_EQ(sha.hex_digest(), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, RawDigestMatchesHex) {
    Sha256 sha;
    sha.update("abc", 3);
    auto raw = sha.finish();
    EXPECT_EQ(raw[0], 0xba);
    EXPECT_EQ(raw[31], 0xad);
}

TEST(HashingSource, MatchesHashingTheSameBytesDirectly) {
    std::string data;
    for (int i = 0; i < 100000; ++i) data += char('a' + (i * 7919) % 26);
    for (std::size_t step : {1u, 63u, 64u, 1000u, 1u << 20}) {
        testing::TrickleSource inner(data, step);
        HashingSource hashing(inner);
        std::string copied;
        char buf[4096];
        std::size_t n;
        while ((n = hashing.read(buf, sizeof buf)) > 0) copied.append(buf, n);
        EXPECT_EQ(copied, data);
        EXPECT_EQ(hashing.bytes(), data.size());
        EXPECT_EQ(hashing.hex_digest(), sha256_hex(data)) << step;
    }
}

// Past its first few MB a source hashes on a thread of its own: the digest
// is still of exactly the bytes read, whatever their chunks, and a source
// given up before its end stops that thread.
TEST(HashingSource, LargeInputsHashedOnAThreadGiveTheSameDigest) {
    std::string data;
    const std::size_t size = 3 * HashingSource::kHashedInline + 12345;
    data.reserve(size);
    for (std::size_t i = 0; data.size() < size; ++i) data += char(i * 2654435761u >> 13);
    for (std::size_t step : {std::size_t{4093}, std::size_t{1} << 18, size}) {
        testing::TrickleSource inner(data, step);
        HashingSource hashing(inner);
        std::string copied;
        std::vector<char> buf(300000);
        std::size_t n;
        while ((n = hashing.read(buf.data(), buf.size())) > 0) copied.append(buf.data(), n);
        EXPECT_TRUE(copied == data) << step;
        EXPECT_EQ(hashing.bytes(), data.size());
        EXPECT_EQ(hashing.hex_digest(), sha256_hex(data)) << step;
    }
    MemorySource inner(data);
    HashingSource abandoned(inner);
    std::vector<char> buf(1 << 20);
    for (int i = 0; i < 6; ++i) abandoned.read(buf.data(), buf.size());
}

TEST(HashingSource, EmptyInput) {
    MemorySource inner("");
    HashingSource hashing(inner);
    char buf[16];
    EXPECT_EQ(hashing.read(buf, sizeof buf), 0u);
    EXPECT_EQ(hashing.hex_digest(), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, ImplementationIsNamed) {
    std::string impl = sha256_implementation();
    EXPECT_TRUE(impl == "sha-ni" || impl == "portable") << impl;
    if (std::getenv("POSESKETCH_SHA256_PORTABLE")) {
        EXPECT_EQ(impl, "portable");
    }
    std::cout << "sha256 implementation: " << impl << "\n";
}

TEST(Sha256, PortableCodeGivesTheSameDigests) {
    // Every test above again, in a child process made to use the portable
    // compression, so that both code paths are checked on machines with the
    // SHA instructions.
    if (std::getenv("POSESKETCH_SHA256_PORTABLE")) GTEST_SKIP() << "already the portable run";
    std::string output;
    std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
    int status = testing::run_command(
        "POSESKETCH_SHA256_PORTABLE=1 '" + self + "' --gtest_filter='Sha256.*:HashingSource.*'", &output);
    EXPECT_EQ(status, 0) << output;
    EXPECT_NE(output.find("sha256 implementation: portable"), std::string::npos) << output;
}

}  // namespace
}  // namespace posesketch
