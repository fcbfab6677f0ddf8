#include "nearest_neighbour_scan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "query_generator.h"

namespace posesketch::quality {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Enough best frames to find `count` of them 0.25 s apart nearly always; the
// scan sorts everything when it does not.
constexpr std::size_t kFirstCut = 2048;

double angle_deg(const glm::dvec2& v) { return std::atan2(v.y, v.x) * 180.0 / kPi; }

// The angle between two directions given by their angles, in [0, 180].
double between(double a, double b) {
    double d = std::fabs(a - b);
    if (d > 180.0) d = 360.0 - d;
    return d;
}

}  // namespace

NearestNeighbourScan::NearestNeighbourScan(const Corpus& corpus, double turn_deg) {
    for (int c = 0; c < static_cast<int>(corpus.clips.size()); ++c) {
        const auto& clip = corpus.clips[c];
        clip_offset_.push_back(static_cast<long>(frames_.size()));
        window_.push_back(hit_window_frames(clip.frame_time));
        for (long f = 0; f < static_cast<long>(clip.poses.size()); ++f) {
            frames_.push_back({c, f});
            const auto projected = frontal_projection(clip.poses[f].frame, clip.up, turn_deg);
            for (const auto& p : projected)
                angle_.push_back(p.x == 0.0 && p.y == 0.0 ? std::numeric_limits<double>::quiet_NaN()
                                                          : angle_deg(p));
        }
    }
}

std::vector<RankedResult> NearestNeighbourScan::nearest(const Sketch& sketch, int count) const {
    std::vector<int> bones;
    std::vector<double> drawn_angle;
    for (int b = 0; b < kBoneCount; ++b) {
        if (const auto d = sketch.bone(static_cast<Bone>(b))) {
            bones.push_back(b);
            drawn_angle.push_back(angle_deg(*d));
        }
    }
    const std::size_t n = frames_.size();
    std::vector<double> dist(n);
    for (std::size_t row = 0; row < n; ++row) {
        const double* a = &angle_[row * kBoneCount];
        double total = 0.0;
        for (std::size_t i = 0; i < bones.size(); ++i) {
            const double v = a[bones[i]];
            total += std::isnan(v) ? 90.0 : between(drawn_angle[i], v);
        }
        dist[row] = total / static_cast<double>(bones.size());
    }

    const auto closer = [&](long x, long y) { return dist[x] != dist[y] ? dist[x] < dist[y] : x < y; };
    std::vector<long> order(n);
    std::iota(order.begin(), order.end(), 0L);
    std::vector<RankedResult> out;
    for (std::size_t cut = std::min(kFirstCut, n);; cut = n) {
        std::partial_sort(order.begin(), order.begin() + static_cast<long>(cut), order.end(), closer);
        out.clear();
        for (std::size_t i = 0; i < cut && static_cast<int>(out.size()) < count; ++i) {
            const FrameRef ref = frames_[order[i]];
            const long window = window_[ref.clip];
            bool near_taken = false;
            for (const auto& r : out)
                near_taken = near_taken || (r.clip == ref.clip && std::labs(r.best_frame - ref.frame) < window);
            if (near_taken) continue;
            RankedResult r;
            r.clip = ref.clip;
            r.start_frame = r.end_frame = r.best_frame = ref.frame;
            r.matched_parts = kPartCount;
            r.best_frame_distance_deg = dist[order[i]];
            out.push_back(r);
        }
        if (static_cast<int>(out.size()) >= count || cut == n) break;
    }
    return out;
}

}  // namespace posesketch::quality
