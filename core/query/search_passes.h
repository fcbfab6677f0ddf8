// What the options ask beyond one plain search (query/search.h): the
// drawing's left-right mirror searched too and the two lists ranked together
// (SearchOptions::mirror), and repeats of one moment passed over
// (SearchOptions::distinct_s), and the first results ranked again with
// their drawn lengths weighed in (SearchOptions::length_weight_deg,
// query/length_fit.h). All are made of plain searches of one drawing,
// `depth` results deep, which this file combines.
#pragma once

#include <functional>
#include <vector>

#include "query/search_options.h"
#include "query/sketch.h"

namespace posesketch {

// One plain search of one drawing (the drawing itself or its mirror), its
// first `depth` results in rank order.
using SearchPass = std::function<std::vector<SearchResult>(const Sketch& drawing, long depth)>;

// Whether the options need more than one plain search `limit` deep.
bool needs_passes(const SearchOptions& options);

// The first `limit` results of the drawing (and its mirror: those rows have
// `mirrored` set), ranked together, without repeats of a moment: a result
// whose best frame lies within distinct_s of a higher-ranked result's in the
// same clip is passed over. Both halves are searched `depth` deep: the first
// `depth` of the merged list are then exact, and passing over repeats, which
// looks only at the results ranked higher, gives the same first results on
// them as on the whole list; when that leaves fewer than `limit`, deeper.
// With a length weight, each result's score adds the weight times the length
// mismatch of its best frame, and the head of the merged list (`limit` + 40
// deep) is ranked again by it, more matched parts still first: a re-ranking
// of the angle ranking's head, not of every match (results taken from below
// the head, when repeats left too few in it, are weighed too and ranked
// among the rest). distinct_s and the length weight
// need frames (each clip's frame time, each best frame's vectors).
std::vector<SearchResult> combined_passes(const Sketch& sketch, const SearchOptions& options, FrameSource* frames,
                                          const SearchPass& pass);

}  // namespace posesketch
