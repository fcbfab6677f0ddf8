// Percentiles of a set of latencies, by the nearest-rank rule.
#pragma once

#include <vector>

namespace posesketch::search_bench {

struct Latency {
    double p50 = 0, p95 = 0, p99 = 0, max = 0;  // milliseconds
};

Latency summarize(std::vector<double> milliseconds);

// The value at fraction q in [0, 1] of the sorted values (nearest rank).
double percentile(std::vector<double> values, double q);

}  // namespace posesketch::search_bench
