#include "base/sha256.h"

#include <algorithm>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define POSESKETCH_SHA_NI 1
#include <cpuid.h>
#include <immintrin.h>
#endif

namespace posesketch {

namespace {

// FIPS 180-4 section 4.2.2: the first 32 bits of the fractional parts of the
// cube roots of the first 64 primes.
constexpr std::uint32_t kRound[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

// Section 5.3.3: the first 32 bits of the fractional parts of the square roots
// of the first 8 primes.
constexpr std::uint32_t kInitial[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                       0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};

inline std::uint32_t rotr(std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

inline std::uint32_t load_be32(const std::uint8_t* p) {
    return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
           std::uint32_t(p[3]);
}

// The FIPS 180-4 section 6.2.2 compression, one 64-byte block at a time.
void compress_portable(std::uint32_t* state, const std::uint8_t* p, std::size_t blocks) {
    for (; blocks; --blocks, p += 64) {
        std::uint32_t w[64];
        for (int t = 0; t < 16; ++t) w[t] = load_be32(p + 4 * t);
        for (int t = 16; t < 64; ++t) {
            std::uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
            std::uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
            w[t] = w[t - 16] + s0 + w[t - 7] + s1;
        }
        std::uint32_t a = state[0], b = state[1], c = state[2], d = state[3];
        std::uint32_t e = state[4], f = state[5], g = state[6], h = state[7];
        for (int t = 0; t < 64; ++t) {
            std::uint32_t big1 = rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25);
            std::uint32_t ch = (e & f) ^ (~e & g);
            std::uint32_t t1 = h + big1 + ch + kRound[t] + w[t];
            std::uint32_t big0 = rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22);
            std::uint32_t maj = (a & b) ^ (a & c) ^ (b & c);
            std::uint32_t t2 = big0 + maj;
            h = g;
            g = f;
            f = e;
            e = d + t1;
            d = c;
            c = b;
            b = a;
            a = t1 + t2;
        }
        state[0] += a;
        state[1] += b;
        state[2] += c;
        state[3] += d;
        state[4] += e;
        state[5] += f;
        state[6] += g;
        state[7] += h;
    }
}

#ifdef POSESKETCH_SHA_NI
// The same compression with the x86 SHA extensions, several times faster:
// every imported byte is hashed, so this is on the import's critical path.
// sha256rnds2 keeps the state as two vectors, {A,B,E,F} and {C,D,G,H} (A in
// the top lane), and does two rounds from the low two lanes of W+K.
#define POSESKETCH_SHA_TARGET __attribute__((target("sha,sse4.1,ssse3")))

POSESKETCH_SHA_TARGET inline void four_rounds(__m128i& abef, __m128i& cdgh, __m128i w, int t) {
    __m128i wk = _mm_add_epi32(w, _mm_loadu_si128(reinterpret_cast<const __m128i*>(kRound + t)));
    cdgh = _mm_sha256rnds2_epu32(cdgh, abef, wk);
    // After two rounds the old {A,B,E,F} is the new {C,D,G,H}: the roles swap.
    abef = _mm_sha256rnds2_epu32(abef, cdgh, _mm_shuffle_epi32(wk, 0x0E));
}

// W[t..t+3] from the four previous groups of four schedule words.
POSESKETCH_SHA_TARGET inline __m128i next_schedule(__m128i w16, __m128i w12, __m128i w8, __m128i w4) {
    __m128i x = _mm_sha256msg1_epu32(w16, w12);                // W[t-16] + sigma0(W[t-15])
    x = _mm_add_epi32(x, _mm_alignr_epi8(w4, w8, 4));          // + W[t-7]
    return _mm_sha256msg2_epu32(x, w4);                        // + sigma1(W[t-2])
}

POSESKETCH_SHA_TARGET void compress_sha_ni(std::uint32_t* state, const std::uint8_t* p, std::size_t blocks) {
    const __m128i byte_swap = _mm_set_epi8(12, 13, 14, 15, 8, 9, 10, 11, 4, 5, 6, 7, 0, 1, 2, 3);
    __m128i dcba = _mm_loadu_si128(reinterpret_cast<const __m128i*>(state));
    __m128i hgfe = _mm_loadu_si128(reinterpret_cast<const __m128i*>(state + 4));
    __m128i badc = _mm_shuffle_epi32(dcba, 0xB1);
    __m128i efgh = _mm_shuffle_epi32(hgfe, 0x1B);
    __m128i abef = _mm_alignr_epi8(badc, efgh, 8);
    __m128i cdgh = _mm_blend_epi16(efgh, badc, 0xF0);
    for (; blocks; --blocks, p += 64) {
        const __m128i abef_in = abef, cdgh_in = cdgh;
        __m128i m0 = _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)), byte_swap);
        __m128i m1 = _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16)), byte_swap);
        __m128i m2 = _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 32)), byte_swap);
        __m128i m3 = _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 48)), byte_swap);
        four_rounds(abef, cdgh, m0, 0);
        four_rounds(abef, cdgh, m1, 4);
        four_rounds(abef, cdgh, m2, 8);
        four_rounds(abef, cdgh, m3, 12);
        for (int t = 16; t < 64; t += 16) {
            m0 = next_schedule(m0, m1, m2, m3);
            four_rounds(abef, cdgh, m0, t);
            m1 = next_schedule(m1, m2, m3, m0);
            four_rounds(abef, cdgh, m1, t + 4);
            m2 = next_schedule(m2, m3, m0, m1);
            four_rounds(abef, cdgh, m2, t + 8);
            m3 = next_schedule(m3, m0, m1, m2);
            four_rounds(abef, cdgh, m3, t + 12);
        }
        abef = _mm_add_epi32(abef, abef_in);
        cdgh = _mm_add_epi32(cdgh, cdgh_in);
    }
    __m128i feba = _mm_shuffle_epi32(abef, 0x1B);
    __m128i dchg = _mm_shuffle_epi32(cdgh, 0xB1);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(state), _mm_blend_epi16(feba, dchg, 0xF0));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(state + 4), _mm_alignr_epi8(dchg, feba, 8));
}

bool cpu_has_sha_ni() {
    unsigned a, b, c, d;
    if (!__get_cpuid(1, &a, &b, &c, &d)) return false;
    const bool ssse3 = c & (1u << 9), sse41 = c & (1u << 19);
    if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;
    const bool sha = b & (1u << 29);
    return ssse3 && sse41 && sha;
}
#endif

using CompressFn = void (*)(std::uint32_t*, const std::uint8_t*, std::size_t);

CompressFn pick_compress() {
#ifdef POSESKETCH_SHA_NI
    if (!std::getenv("POSESKETCH_SHA256_PORTABLE") && cpu_has_sha_ni()) return compress_sha_ni;
#endif
    return compress_portable;
}

// Chosen on first use rather than at static initialisation, so that hashing
// from another file's static constructor is safe too.
CompressFn compress_fn() {
    static const CompressFn chosen = pick_compress();
    return chosen;
}

void compress(std::uint32_t* state, const std::uint8_t* p, std::size_t blocks) { compress_fn()(state, p, blocks); }

}  // namespace

Sha256::Sha256() { std::memcpy(h_, kInitial, sizeof h_); }

const char* sha256_implementation() {
#ifdef POSESKETCH_SHA_NI
    if (compress_fn() == compress_sha_ni) return "sha-ni";
#endif
    return "portable";
}

void Sha256::update(const void* data, std::size_t n) {
    // Nothing to add; data may then be null (an empty chunk), and memcpy
    // from null is undefined even for no bytes.
    if (n == 0) return;
    const auto* p = static_cast<const std::uint8_t*>(data);
    total_ += n;
    if (buf_len_) {
        std::size_t take = std::min<std::size_t>(n, 64 - buf_len_);
        std::memcpy(buf_ + buf_len_, p, take);
        buf_len_ += take;
        p += take;
        n -= take;
        if (buf_len_ < 64) return;
        compress(h_, buf_, 1);
        buf_len_ = 0;
    }
    // Whole blocks straight from the caller's memory, without a copy.
    if (n >= 64) {
        compress(h_, p, n / 64);
        p += n / 64 * 64;
        n %= 64;
    }
    if (n) std::memcpy(buf_, p, n);
    buf_len_ = n;
}

std::array<std::uint8_t, 32> Sha256::finish() {
    // Pads a copy so that the running hash is left as it was: hex_digest() may
    // be asked more than once, and hashing can go on after it.
    Sha256 tail = *this;
    std::uint64_t bits = total_ * 8;
    std::uint8_t pad[72] = {0x80};
    std::size_t pad_len = (buf_len_ < 56 ? 56 : 120) - buf_len_;
    for (int i = 0; i < 8; ++i) pad[pad_len + i] = std::uint8_t(bits >> (56 - 8 * i));
    tail.update(pad, pad_len + 8);
    std::array<std::uint8_t, 32> out;
    for (int i = 0; i < 8; ++i) {
        out[4 * i] = std::uint8_t(tail.h_[i] >> 24);
        out[4 * i + 1] = std::uint8_t(tail.h_[i] >> 16);
        out[4 * i + 2] = std::uint8_t(tail.h_[i] >> 8);
        out[4 * i + 3] = std::uint8_t(tail.h_[i]);
    }
    return out;
}

std::string Sha256::hex_digest() {
    static const char digits[] = "0123456789abcdef";
    std::string hex;
    hex.reserve(64);
    for (std::uint8_t byte : finish()) {
        hex += digits[byte >> 4];
        hex += digits[byte & 15];
    }
    return hex;
}

// Hashes the chunks it is given, in order, on its own thread. At most
// kQueuedChunks wait at a time; the reader waits for room beyond that, so
// that memory stays a few of its chunks whatever the file's size.
class HashingSource::Worker {
public:
    explicit Worker(Sha256& sha) : sha_(sha), thread_([this] { run(); }) {}
    ~Worker() { finish(); }

    void add(const char* data, std::size_t n) {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] { return queued_.size() < kQueuedChunks; });
        std::vector<char> chunk;
        if (!spare_.empty()) {
            chunk = std::move(spare_.back());
            spare_.pop_back();
        }
        lock.unlock();
        chunk.assign(data, data + n);  // outside the lock: the copy is the reader's one cost
        lock.lock();
        queued_.push_back(std::move(chunk));
        changed_.notify_all();
    }

    // Every chunk added is hashed when this returns.
    void finish() {
        if (!thread_.joinable()) return;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            done_ = true;
        }
        changed_.notify_all();
        thread_.join();
    }

private:
    static constexpr std::size_t kQueuedChunks = 4;

    void run() {
        std::unique_lock<std::mutex> lock(mutex_);
        for (;;) {
            changed_.wait(lock, [&] { return done_ || !queued_.empty(); });
            if (queued_.empty()) return;  // done, and nothing left
            std::vector<char> chunk = std::move(queued_.front());
            queued_.pop_front();
            changed_.notify_all();
            lock.unlock();
            sha_.update(chunk.data(), chunk.size());
            lock.lock();
            spare_.push_back(std::move(chunk));
        }
    }

    Sha256& sha_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<std::vector<char>> queued_;
    std::vector<std::vector<char>> spare_;  // chunks hashed, kept for their memory
    bool done_ = false;
    std::thread thread_;  // last: starts once the rest is built
};

HashingSource::HashingSource(ByteSource& inner) : inner_(inner) {}

HashingSource::~HashingSource() = default;

std::size_t HashingSource::read(char* buf, std::size_t n) {
    const std::size_t got = inner_.read(buf, n);
    if (!worker_ && bytes_ + got > kHashedInline) worker_ = std::make_unique<Worker>(sha_);
    if (got == 0) return got;
    if (worker_)
        worker_->add(buf, got);
    else
        sha_.update(buf, got);
    bytes_ += got;
    return got;
}

std::string HashingSource::hex_digest() {
    if (worker_) worker_->finish();
    return sha_.hex_digest();
}

}  // namespace posesketch
