#include "interval_join.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace posesketch {

int part_count(PartMask mask) {
    int n = 0;
    for (; mask; mask &= mask - 1) ++n;
    return n;
}

namespace {

bool precedes(const ClipInterval& a, const ClipInterval& b) {
    if (a.clip_id != b.clip_id) return a.clip_id < b.clip_id;
    return a.start_frame < b.start_frame;
}

void copy_keys(const MatchInterval& from, MatchInterval& to) {
    for (int p = 0; p < kPartCount; ++p)
        if (from.parts & (1u << p)) to.keys[p] = from.keys[p];
}

}  // namespace

std::vector<MatchInterval> union_of_segments(Part part, std::vector<ClipInterval> segments) {
    // Each key's lookup is already ordered; a full sort is simpler than a
    // k-way merge and costs little next to the lookups themselves.
    std::sort(segments.begin(), segments.end(), precedes);
    std::vector<MatchInterval> out;
    out.reserve(segments.size());
    for (const auto& s : segments) {
        if (s.end_frame < s.start_frame)
            throw std::runtime_error(std::string("index is inconsistent: a ") + part_name(part) +
                                     " segment of clip " + std::to_string(s.clip_id) +
                                     " ends (frame " + std::to_string(s.end_frame) +
                                     ") before it starts (frame " +
                                     std::to_string(s.start_frame) + "); rebuild the index");
        if (!out.empty() && out.back().clip_id == s.clip_id && s.start_frame <= out.back().end_frame)
            throw std::runtime_error(std::string("index is inconsistent: ") + part_name(part) +
                                     " segments of clip " + std::to_string(s.clip_id) +
                                     " overlap at frames " + std::to_string(s.start_frame) + ".." +
                                     std::to_string(std::min(s.end_frame, out.back().end_frame)) +
                                     "; rebuild the index");
        MatchInterval m;
        m.clip_id = s.clip_id;
        m.start_frame = s.start_frame;
        m.end_frame = s.end_frame;
        m.parts = part_bit(part);
        m.keys[static_cast<int>(part)] = s.key;
        out.push_back(m);
    }
    return out;
}

std::vector<MatchInterval> interval_join(const std::vector<MatchInterval>& a,
                                         const std::vector<MatchInterval>& b) {
    std::vector<MatchInterval> out;
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        const MatchInterval& x = a[i];
        const MatchInterval& y = b[j];
        if (x.clip_id != y.clip_id) {
            if (x.clip_id < y.clip_id) ++i; else ++j;
            continue;
        }
        const long lo = std::max(x.start_frame, y.start_frame);
        const long hi = std::min(x.end_frame, y.end_frame);
        if (lo <= hi) {
            MatchInterval m;
            m.clip_id = x.clip_id;
            m.start_frame = lo;
            m.end_frame = hi;
            m.parts = x.parts | y.parts;
            copy_keys(x, m);
            copy_keys(y, m);
            out.push_back(m);
        }
        // The one that ends first cannot meet anything later in the other list.
        if (x.end_frame < y.end_frame) ++i; else ++j;
    }
    return out;
}

std::vector<MatchInterval> overlay(const std::vector<const std::vector<MatchInterval>*>& lists) {
    const std::size_t n = lists.size();
    std::vector<std::size_t> next_index(n, 0);
    auto current = [&](std::size_t l) -> const MatchInterval* {
        return next_index[l] < lists[l]->size() ? &(*lists[l])[next_index[l]] : nullptr;
    };

    std::vector<MatchInterval> out;
    std::size_t total = 0;
    for (const auto* l : lists) total += l->size();
    out.reserve(total);
    for (;;) {
        bool any = false;
        std::int64_t clip = 0;
        for (std::size_t l = 0; l < n; ++l)
            if (const auto* c = current(l); c && (!any || c->clip_id < clip)) {
                clip = c->clip_id;
                any = true;
            }
        if (!any) break;

        long frame = std::numeric_limits<long>::max();
        for (std::size_t l = 0; l < n; ++l)
            if (const auto* c = current(l); c && c->clip_id == clip)
                frame = std::min(frame, c->start_frame);

        for (;;) {
            // Invariant: every current interval of this clip ends at or after `frame`.
            MatchInterval piece;
            piece.clip_id = clip;
            piece.start_frame = frame;
            long boundary = std::numeric_limits<long>::max();
            bool in_clip = false;
            for (std::size_t l = 0; l < n; ++l) {
                const auto* c = current(l);
                if (!c || c->clip_id != clip) continue;
                in_clip = true;
                if (c->start_frame <= frame) {
                    piece.parts |= c->parts;
                    copy_keys(*c, piece);
                    boundary = std::min(boundary, c->end_frame + 1);
                } else {
                    boundary = std::min(boundary, c->start_frame);
                }
            }
            if (!in_clip) break;
            if (piece.parts) {
                piece.end_frame = boundary - 1;
                out.push_back(piece);
            }
            frame = boundary;
            for (std::size_t l = 0; l < n; ++l)
                while (const auto* c = current(l)) {
                    if (c->clip_id != clip || c->end_frame >= frame) break;
                    ++next_index[l];
                }
        }
    }
    return out;
}

}  // namespace posesketch
