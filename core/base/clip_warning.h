// What an import says about a file it accepts but finds odd: a frame row more
// than "Frames:" announces, a named End Site, an up axis that disagrees with
// the skeleton, a limb that stays straight through the whole take. The reader
// and the ingest pipeline report them the same way, as ClipWarnings in the
// clip's summary; posesketch-load prints them and bvh_import() stores them
// (table clip_warnings), so that both ingest paths say the same thing.
#pragma once

#include <string>

namespace posesketch {

enum class WarningKind { named_end_site, extra_frame_row, up_axis, straight_limb };

// "named_end_site", "extra_frame_row", "up_axis", "straight_limb": the names
// clip_warnings.kind stores.
const char* warning_kind_name(WarningKind kind);

struct ClipWarning {
    WarningKind kind;
    long line = 0;        // 1-based line of the file; 0 for a warning about the whole clip
    std::string message;  // without path, line or "warning: "
};

// "path:line: warning: message", or "path: warning: message" when line is 0.
std::string warning_text(const std::string& path, const ClipWarning& warning);

}  // namespace posesketch
