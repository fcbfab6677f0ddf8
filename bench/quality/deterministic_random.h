// Random numbers that come out the same on every platform and standard library.
// std::mt19937_64's output sequence is fixed by the C++ standard, but the
// distributions (uniform_real_distribution, normal_distribution) are not, so
// the benchmark turns raw engine output into numbers itself.
#pragma once

#include <cstdint>
#include <random>

namespace posesketch::quality {

// SplitMix64's finaliser: derives independent seeds from (seed, stream), so
// that each query draws from its own stream and adding queries or levels never
// shifts the numbers of the others.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream);

class DeterministicRandom {
public:
    explicit DeterministicRandom(std::uint64_t seed) : engine_(seed) {}

    // Uniform in [0, 1), from the top 53 bits of one engine output.
    double unit();
    double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
    // Standard normal, by the Box–Muller transform of two unit() draws (one
    // value per call; the second of the pair is not kept).
    double normal();
    // Uniform in [0, n), n > 0, without modulo bias.
    std::uint64_t below(std::uint64_t n);

private:
    std::mt19937_64 engine_;
};

}  // namespace posesketch::quality
