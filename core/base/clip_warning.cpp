#include "base/clip_warning.h"

namespace posesketch {

const char* warning_kind_name(WarningKind kind) {
    switch (kind) {
        case WarningKind::named_end_site: return "named_end_site";
        case WarningKind::extra_frame_row: return "extra_frame_row";
        case WarningKind::up_axis: return "up_axis";
        case WarningKind::straight_limb: return "straight_limb";
    }
    return "unknown";
}

std::string warning_text(const std::string& path, const ClipWarning& warning) {
    std::string text = path;
    if (warning.line > 0) text += ":" + std::to_string(warning.line);
    return text + ": warning: " + warning.message;
}

}  // namespace posesketch
