// The closest frame of a run (closest_frame.h).
#include "query/closest_frame.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "features/frontal_projection.h"
#include "index/inconsistent_index.h"
#include "index/segment_index.h"

namespace posesketch {
namespace {

constexpr double kPi = 3.14159265358979323846;

double angle_between_deg(glm::dvec2 a, glm::dvec2 b) {
    const double la = glm::length(a), lb = glm::length(b);
    if (la == 0.0 || lb == 0.0) return 90.0;
    // atan2 of cross and dot stays accurate near 0 and 180 degrees, where acos does not.
    const double cross = a.x * b.y - a.y * b.x;
    const double dot = a.x * b.x + a.y * b.y;
    return std::abs(std::atan2(cross, dot)) * 180.0 / kPi;
}

}  // namespace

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

ShapeFit closest_frame(const DrawingCells& drawing, const DirectionCell* cells, long start_frame, long end_frame) {
    return *closest_frame_within(drawing, cells, start_frame, end_frame, kAnyScore);
}

std::optional<ShapeFit> closest_frame_within(const DrawingCells& drawing, const DirectionCell* cells,
                                             long start_frame, long end_frame, ScoreUnits enough) {
    std::optional<ShapeFit> best;
    for (long f = start_frame; f <= end_frame; ++f, cells += kBoneCount) {
        // Only a strictly lower score moves the best: the earliest frame wins ties.
        const ScoreUnits reach = best ? best->units - 1 : enough;
        if (best && best->units == 0) break;
        const ScoreUnits units = drawing.frame_score(cells, reach);
        if (units <= reach) best = ShapeFit{f, units, 0.0};
    }
    if (best) best->score = drawing.degrees(best->units);
    return best;
}

ShapeFit closest_frame(const DrawingCells& drawing, FrameSource& frames, std::int64_t clip_id, long start_frame,
                       long end_frame, std::vector<BoneFrame>& buffer) {
    buffer.clear();
    frames.frames(clip_id, start_frame, end_frame, buffer);
    const auto expected = static_cast<std::size_t>(end_frame - start_frame + 1);
    if (buffer.size() != expected)
        throw InconsistentIndex("frame vectors of clip " + std::to_string(clip_id) + " frames " +
                                std::to_string(start_frame) + ".." + std::to_string(end_frame) +
                                " are missing (got " + std::to_string(buffer.size()) + " of " +
                                std::to_string(expected) + ")");
    const UpAxis up = frames.up_axis(clip_id);
    std::vector<DirectionCell> cells;
    cells.reserve(expected * kBoneCount);
    for (const BoneFrame& frame : buffer) {
        const auto row = frame_direction_cells(frame, up);
        cells.insert(cells.end(), row.begin(), row.end());
    }
    return closest_frame(drawing, cells.data(), start_frame, end_frame);
}

std::optional<ShapeFit> closest_indexed_frame(const DrawingCells& drawing, const SegmentIndex& index,
                                              FrameSource& frames, std::uint32_t clip, long start_frame,
                                              long end_frame, std::vector<BoneFrame>& buffer, ScoreUnits enough) {
    if (index.has_directions(clip))
        return closest_frame_within(drawing, index.directions(clip, static_cast<std::int32_t>(start_frame)),
                                    start_frame, end_frame, enough);
    const ShapeFit fit = closest_frame(drawing, frames, index.clip_id(clip), start_frame, end_frame, buffer);
    if (fit.units > enough) return std::nullopt;
    return fit;
}

ShapeFit closest_frame(const DrawingCells& drawing, const SegmentIndex& index, FrameSource& frames,
                       std::int64_t clip_id, long start_frame, long end_frame, std::vector<BoneFrame>& buffer) {
    const auto clip = index.clip_number(clip_id);
    if (!clip) throw InconsistentIndex("clip " + std::to_string(clip_id) + " has no segments in the index");
    return *closest_indexed_frame(drawing, index, frames, *clip, start_frame, end_frame, buffer, kAnyScore);
}

}  // namespace posesketch
