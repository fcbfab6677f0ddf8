#include "ranking.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "frontal_projection.h"

namespace posesketch {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool earlier_in_database(const SearchResult& a, const SearchResult& b) {
    if (a.clip_id != b.clip_id) return a.clip_id < b.clip_id;
    return a.start_frame < b.start_frame;
}

long duration(const SearchResult& r) { return r.end_frame - r.start_frame + 1; }

double angle_between_deg(glm::dvec2 a, glm::dvec2 b) {
    const double la = glm::length(a), lb = glm::length(b);
    if (la == 0.0 || lb == 0.0) return 90.0;
    // atan2 of cross and dot stays accurate near 0 and 180 degrees, where acos does not.
    const double cross = a.x * b.y - a.y * b.x;
    const double dot = a.x * b.x + a.y * b.y;
    return std::abs(std::atan2(cross, dot)) * 180.0 / kPi;
}

}  // namespace

bool ranks_before(const SearchResult& a, const SearchResult& b, RankMode mode) {
    if (a.matched_parts != b.matched_parts) return a.matched_parts > b.matched_parts;
    if (mode == RankMode::paper) {
        if (a.frequency != b.frequency) return a.frequency > b.frequency;
        if (duration(a) != duration(b)) return duration(a) > duration(b);
    } else {
        // A missing score (NaN) sorts after every real one.
        const bool a_scored = !std::isnan(a.score), b_scored = !std::isnan(b.score);
        if (a_scored != b_scored) return a_scored;
        if (a_scored && a.score != b.score) return a.score < b.score;
    }
    return earlier_in_database(a, b);
}

void rank_results(std::vector<SearchResult>& results, RankMode mode) {
    std::sort(results.begin(), results.end(),
              [mode](const SearchResult& a, const SearchResult& b) { return ranks_before(a, b, mode); });
    for (std::size_t i = 0; i < results.size(); ++i) results[i].rank = static_cast<long>(i) + 1;
}

double shape_distance(const Sketch& sketch, const BoneFrame& frame, UpAxis up) {
    const FrontalPlane plane(frame.root_vector, up);
    double total = 0.0;
    int drawn = 0;
    for (int b = 0; b < kBoneCount; ++b) {
        const auto d = sketch.bone(static_cast<Bone>(b));
        if (!d) continue;
        total += angle_between_deg(*d, plane.project(frame.bones[b]));
        ++drawn;
    }
    if (drawn == 0) throw std::invalid_argument("shape_distance: the sketch draws no bone");
    return total / drawn;
}

ShapeFit best_shape_fit(const Sketch& sketch, const std::vector<BoneFrame>& frames,
                        long first_frame, UpAxis up) {
    if (frames.empty()) throw std::invalid_argument("best_shape_fit: no frames");
    ShapeFit best{first_frame, shape_distance(sketch, frames[0], up)};
    for (std::size_t i = 1; i < frames.size(); ++i) {
        const double s = shape_distance(sketch, frames[i], up);
        if (s < best.score) best = {first_frame + static_cast<long>(i), s};
    }
    return best;
}

ShapeFit best_shape_fit(const Sketch& sketch, FrameSource& frames, std::int64_t clip_id,
                        long start_frame, long end_frame, std::vector<BoneFrame>& buffer) {
    buffer.clear();
    frames.frames(clip_id, start_frame, end_frame, buffer);
    const auto expected = static_cast<std::size_t>(end_frame - start_frame + 1);
    if (buffer.size() != expected)
        throw std::runtime_error("frame vectors of clip " + std::to_string(clip_id) + " frames " +
                                 std::to_string(start_frame) + ".." + std::to_string(end_frame) +
                                 " are missing (got " + std::to_string(buffer.size()) + " of " +
                                 std::to_string(expected) + "); rebuild the index");
    return best_shape_fit(sketch, buffer, start_frame, frames.up_axis(clip_id));
}

std::optional<ShapeFit> bounded_shape_fit(const Sketch& sketch, const DrawingBounds& bounds, FrameSource& frames,
                                          std::int64_t clip_id, long start_frame, long end_frame,
                                          const DirectionCell* cells, double enough, std::vector<BoneFrame>& buffer) {
    // Frames closest bound first; on equal bounds the earlier first.
    std::vector<std::pair<unsigned, long>> order;
    order.reserve(static_cast<std::size_t>(end_frame - start_frame + 1));
    bool exact = true;  // every frame's score within the slack of its bound
    for (long f = start_frame; f <= end_frame; ++f, cells += kBoneCount) {
        order.push_back({bounds.frame(cells), f});
        exact = exact && bounds.frame_is_exact(cells);
    }
    std::sort(order.begin(), order.end());
    if (bounds.degrees(order.front().first) - 1e-9 > enough) return std::nullopt;
    if (exact) {
        // The lowest-bound frame scores at most its bound plus the slack, and
        // every frame scores at least its bound: the closest frame is among
        // those within the slack of the lowest. One read of their range.
        const unsigned within = order.front().first + bounds.slack();
        long first = order.front().second, last = first;
        for (const auto& [cells_apart, f] : order) {
            if (cells_apart > within) break;
            first = std::min(first, f);
            last = std::max(last, f);
        }
        // Frames of the range beyond the slack cannot tie the best: scoring them changes nothing.
        const ShapeFit fit = best_shape_fit(sketch, frames, clip_id, first, last, buffer);
        if (fit.score > enough) return std::nullopt;
        return fit;
    }
    std::optional<ShapeFit> best;
    for (const auto& [cells_apart, f] : order) {
        // A frame tied with the best at its bound may still be earlier: read it.
        const double reach = best ? std::min(best->score, enough) : enough;
        if (bounds.degrees(cells_apart) - 1e-9 > reach) break;
        const ShapeFit fit = best_shape_fit(sketch, frames, clip_id, f, f, buffer);
        if (!best || fit.score < best->score || (fit.score == best->score && f < best->best_frame)) best = fit;
    }
    if (best && best->score > enough) return std::nullopt;
    return best;
}

std::optional<ShapeFit> closest_frame(const Sketch& sketch, const DrawingBounds& bounds, const SegmentIndex& index,
                                      FrameSource& frames, std::int64_t clip_id, long start_frame, long end_frame,
                                      double enough, std::vector<BoneFrame>& buffer) {
    const auto clip = index.clip_number(clip_id);
    if (clip && index.has_directions(*clip))
        return bounded_shape_fit(sketch, bounds, frames, clip_id, start_frame, end_frame,
                                 index.directions(*clip, static_cast<std::int32_t>(start_frame)), enough, buffer);
    const ShapeFit fit = best_shape_fit(sketch, frames, clip_id, start_frame, end_frame, buffer);
    if (fit.score > enough) return std::nullopt;
    return fit;
}

}  // namespace posesketch
