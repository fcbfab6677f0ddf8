// The one error for stored data that contradicts itself (segments that
// overlap, frames the segments name but the frames table lacks, a segment row
// out of range): the core's index and the SQLite glue both throw it, and its
// message always ends by saying what mends it.
#pragma once

#include <stdexcept>
#include <string>

namespace posesketch {

class InconsistentIndex : public std::runtime_error {
public:
    // what_is_wrong: "index is inconsistent: a torso segment of clip 8 ..." or
    // "frame vectors of clip 4 ... are missing"; "; rebuild the index" follows.
    explicit InconsistentIndex(const std::string& what_is_wrong)
        : std::runtime_error(what_is_wrong + "; rebuild the index") {}
};

}  // namespace posesketch
