#include "latency_stats.h"

#include <algorithm>
#include <cmath>

namespace posesketch::search_bench {

double percentile(std::vector<double> values, double q) {
    if (values.empty()) return 0.0;
    std::sort(values.begin(), values.end());
    const auto rank = static_cast<std::size_t>(std::ceil(q * values.size()));
    return values[rank == 0 ? 0 : rank - 1];
}

Latency summarize(std::vector<double> ms) {
    Latency l;
    if (ms.empty()) return l;
    l.p50 = percentile(ms, 0.50);
    l.p95 = percentile(ms, 0.95);
    l.p99 = percentile(ms, 0.99);
    l.max = *std::max_element(ms.begin(), ms.end());
    return l;
}

}  // namespace posesketch::search_bench
