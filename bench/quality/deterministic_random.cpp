#include "deterministic_random.h"

#include <cmath>

namespace posesketch::quality {

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double DeterministicRandom::unit() {
    return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double DeterministicRandom::normal() {
    constexpr double kTwoPi = 6.28318530717958647692;
    const double u1 = 1.0 - unit();  // (0, 1]: log stays finite
    const double u2 = unit();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

std::uint64_t DeterministicRandom::below(std::uint64_t n) {
    // Reject the incomplete last block of the 2^64 range.
    const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n + 1) % n;
    std::uint64_t x;
    do {
        x = engine_();
    } while (x > limit);
    return x % n;
}

}  // namespace posesketch::quality
